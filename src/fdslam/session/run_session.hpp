#pragma once
// A run of the SLAM pipeline on a data set, start to end: the data set opened and its frames selected, the
// pipeline fitted to it, a saved map loaded, every frame through pipeline::System, the back-end finished,
// the outputs written (trajectory.txt, lost_frames.txt, submaps.txt, timing.csv, stats.json, config.yaml,
// mesh.ply, a saved map, report.html) and the run scored against the data set's ground truth. What `fdslam
// run` does; the CLI only turns flags into RunSettings and prints the RunResult.
//
// A run never leaves a stale mix of two runs in its folder, rewrites its progress files every 100 frames
// (a killed run leaves readable files), and stops cleanly after the current frame on SIGINT / SIGTERM, on
// a frame that cannot be read (unless skipped) or on a map past its memory limit, writing every output but
// the mesh. Its verdict says whether its outputs can be trusted (run_verdict.hpp).
//
// Thread-safety: one run at a time per process (it installs the signal handlers while tracking).
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fdslam/eval/reconstruction_error.hpp"
#include "fdslam/eval/run_evaluation.hpp"
#include "fdslam/eval/trajectory_error.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/io/frame_selection.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/pipeline/config.hpp"
#include "fdslam/pipeline/frame_record.hpp"
#include "fdslam/session/run_verdict.hpp"

namespace fdslam::session {

/// What a run is asked to do (`fdslam run`'s flags).
struct RunSettings {
  std::string dataset;              ///< data-set folder
  std::string out_dir = "out/run";  ///< output folder (an earlier run's outputs there are replaced)
  io::FrameSelection selection;     ///< frames to run
  std::string save_map_dir;         ///< also save the map here ("": no)
  std::string map_dir;              ///< start inside this saved map ("": no)
  double max_map_bytes = 0.0;       ///< stop past this map size (0: default_max_map_memory())
  bool mesh = true;                 ///< global fusion and mesh.ply
  bool skip_bad_frames = false;     ///< skip frames that cannot be read instead of stopping there
  bool report = false;              ///< report.html at the end
  bool stop_on_signals = true;      ///< SIGINT / SIGTERM stop the run cleanly while it tracks
};

/// The configuration of a run: the data set's reading, the pipeline and the evaluation.
struct RunConfig {
  io::DatasetConfig dataset;
  pipeline::PipelineConfig pipeline;
  eval::AteConfig ate;
  eval::RpeConfig rpe;
  eval::ReconstructionConfig recon;
  /// config.yaml's text for the configuration the run resolved (fitted to the data set, a loaded map's
  /// voxels); empty: no config.yaml. The CLI writes its YAML.
  std::function<std::string(const pipeline::PipelineConfig& resolved)> config_text;
};

/// What a run tells while it tracks (every member may be left empty).
struct RunObserver {
  std::function<void(std::size_t frames)> tracking_started;  ///< the frames selected
  /// After each frame: frames done, and a short status ("31.2 fps, 4 sub-maps, 0 lost").
  std::function<void(std::size_t done, const std::string& status)> frame_done;
  std::function<void()> tracking_finished;
  /// Asked before each frame: a non-empty reason stops the run there, as a signal does.
  std::function<std::string()> stop;
};

/// A finished (or stopped) run.
struct RunResult {
  RunVerdict verdict;                             ///< status, its reasons, the exit code
  std::vector<pipeline::FrameRecord> frames;      ///< every processed frame: poses in sub-maps, lost, timings
  std::vector<io::StampedPose> trajectory;        ///< T_world_camera of the frames with a known pose
  std::optional<eval::RunEvaluation> evaluation;  ///< against the ground truth, where the data set has it
  nlohmann::json stats;                           ///< stats.json as written
  bool mesh_written = false;
  std::string report_path;  ///< report.html, "" when not asked for or not written (a warning says why)
  std::string out_dir;
};

/// Runs the data set. Throws InputError (naming the file or option) for bad input found before the run
/// starts: a missing data set, an output folder that is the data set's or holds other files, a bad map,
/// settings that do not go together, a first frame whose map alone would take half the memory limit.
/// Problems during the run end it with a verdict instead (RunResult::verdict).
RunResult run_session(const RunSettings& settings, const RunConfig& config, const RunObserver& observer = {});

}  // namespace fdslam::session
