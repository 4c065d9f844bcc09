// fdslam run DATASET --out DIR: the SLAM pipeline on a data set (session::run_session), its flags and what
// it prints.
#include <iomanip>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include <spdlog/spdlog.h>

#include "fdslam/app/command.hpp"
#include "fdslam/app/config.hpp"
#include "fdslam/app/progress.hpp"
#include "fdslam/io/frame_selection.hpp"
#include "fdslam/session/run_session.hpp"

namespace fdslam::app {
namespace {

constexpr const char* kRunHelpFooter =
    R"(Outputs (in --out, default out/run; an earlier run's files there are replaced as a whole, and a
folder holding other files is refused):
  trajectory.txt   T_world_camera of every frame with a pose (TUM format: t tx ty tz qx qy qz qw); frames
                   lost and never relocalised are left out, lost_frames.txt lists them
  lost_frames.txt  frames without a pose in the map and why;  submaps.txt  sub-maps and their poses
  timing.csv       per-frame timings and tracking figures;   mesh.ply  the fused model (not with --no-mesh)
  stats.json       status (ok / failed / interrupted, with reasons), tracked fraction, loops,
                   relocalisations, fps, memory; ATE / RPE / drift (on the frames with a pose) where the data
                   set has ground truth, which is written as groundtruth.txt
  config.yaml      the configuration the run used
With --save-map DIR, the map goes into DIR: manifest.json (format version, camera, sub-map poses, file
checksums), submap_<id>.tsdf (zstd-compressed TSDF blocks), keyframe_<id>.png and keyframe_<id>.depth.png.
With --map DIR, the run starts in that saved map (same camera; its voxel size and truncation apply): the
first frame is lost to it until a frame is relocalised against its keyframes (or a closed sub-map by its
descriptors, or a loop at the end); then the trajectory is in the map's world frame. A run that never
relocalises leaves the loaded map the map, and its own frames without a pose. With --localise-only the map
is not changed: each frame is tracked against it, or relocalised against its keyframes, or has no pose.
trajectory.txt, lost_frames.txt and timing.csv are rewritten every 100 frames, so a killed run leaves
readable files; Ctrl-C or SIGTERM stops after the current frame and writes every output but the mesh.

Exit codes: 0 ok; 1 internal error; 2 bad input or usage; 3 the run failed (under half of the frames have a
pose, or no frame has depth: the scores are not to be trusted); 4 interrupted (signal, a bad frame, or a
map grown past --max-map-memory).

Examples:
  fdslam run data/rgbd_dataset_freiburg1_xyz --out out/xyz
  fdslam run data/redkitchen --frames 0:400,650:1000 --no-mesh     (a kidnapped camera)
  fdslam run data/room --stride 3 -c my.yaml -j 2
  fdslam run data/redkitchen --frames 0:500 --save-map out/map_a
  fdslam run data/redkitchen --frames 500:1000 --map out/map_a --save-map out/map_b   (a second session))";

class RunCommand : public Command {
 public:
  explicit RunCommand(CLI::App& app) {
    sub_ = app.add_subcommand("run",
                              "Run SLAM on a data set; writes trajectory, mesh, sub-maps, timing and stats");
    sub_->add_option("DATASET", settings_.dataset,
                     "Data-set folder (TUM, ICL-NUIM, 7-Scenes, ScanNet or 'fdslam synth' output)")
        ->required();
    sub_->add_option("--out", settings_.out_dir, "Output folder (default out/run)");
    sub_->add_option("--frames", settings_.selection.ranges,
                     "Frame index ranges to run, half-open and in order, e.g. 0:400,650:1000 (a kidnapped "
                     "camera); END may be left out (default all)");
    sub_->add_option("--stride", settings_.selection.stride,
                     "Keep every N-th frame of the selection (a fast camera; default 1)")
        ->check(positive_number());
    sub_->add_option("--max-frames", settings_.selection.max_frames,
                     "Process at most this many frames of the selection (default all)")
        ->check(positive_number());
    sub_->add_option("--max-map-memory", max_map_gb_,
                     "Stop the run (writing its outputs, exit 4) when the map takes more than this many GB; "
                     "a first frame whose map alone would take half of it is refused (default a quarter "
                     "of the physical memory)")
        ->check(positive_number());
    sub_->add_option("--save-map", settings_.save_map_dir,
                     "Also save the map into this folder (sub-map TSDFs, poses, keyframes; an earlier saved "
                     "map there is replaced), for a later session");
    sub_->add_option("--map", settings_.map_dir,
                     "Start inside a map saved by --save-map: the run relocalises into it (from its first "
                     "frames, or when it sees a known place) and extends it; --save-map saves the extended "
                     "map (into another folder)");
    sub_->add_flag("--localise-only", localise_only_,
                   "With --map: track in the saved map without changing it (no integration, no new "
                   "sub-maps, no back-end); lost frames are relocalised against its keyframes");
    sub_->add_flag("--report", settings_.report,
                   "Also write report.html into --out at the end (as 'fdslam report'): plots, figures and a "
                   "3-D view of the mesh, in one page that opens from disk");
    sub_->add_flag("--no-mesh", no_mesh_, "Skip global fusion and mesh export");
    sub_->add_flag("--skip-bad-frames", settings_.skip_bad_frames,
                   "Skip (and count) frames whose images cannot be read, instead of stopping there");
    sub_->add_flag("--no-backend", no_backend_,
                   "Dense odometry and sub-maps only: no feature map, no bundle adjustment");
    flags_.add_to(*sub_);
    sub_->footer(kRunHelpFooter);
  }
  CLI::App* subcommand() const override { return sub_; }
  void apply_flags(AppConfig& c) const override {
    flags_.apply(c.dataset);
    if (no_backend_) c.pipeline.use_backend = false;
    if (localise_only_) c.pipeline.localise_only = true;
  }

  int run(const AppConfig& config, std::ostream& out) override {
    session::RunSettings settings = settings_;
    settings.max_map_bytes = max_map_gb_ * 1e9;
    settings.mesh = !no_mesh_;
    session::RunConfig run_config{config.dataset, config.pipeline, config.ate, config.rpe, config.recon, {}};
    run_config.config_text = [&config](const pipeline::PipelineConfig& resolved) {
      AppConfig c = config;
      c.pipeline = resolved;
      return to_yaml(c);
    };
    std::optional<ProgressBar> bar;
    session::RunObserver observer;
    observer.tracking_started = [&](std::size_t frames) { bar.emplace("tracking", frames); };
    observer.frame_done = [&](std::size_t done, const std::string& status) { bar->update(done, status); };
    observer.tracking_finished = [&] { bar->finish(); };
    const session::RunResult result = session::run_session(settings, run_config, observer);
    print_summary(result.stats, result.mesh_written, out);
    if (!result.report_path.empty()) out << "report: " + result.report_path + "\n";
    print_verdict(result.verdict, out);
    return result.verdict.exit_code();
  }

 private:
  static void print_verdict(const session::RunVerdict& verdict, std::ostream& out) {
    if (verdict.status == session::RunStatus::Ok) return;
    std::string line = verdict.status == session::RunStatus::Failed ? "RUN FAILED" : "RUN INTERRUPTED";
    for (std::size_t i = 0; i < verdict.reasons.size(); ++i) line += (i ? "; " : ": ") + verdict.reasons[i];
    out << line << "\n";
    spdlog::error("{} (exit code {})", line, verdict.exit_code());
  }

  void print_summary(const nlohmann::json& stats, bool with_mesh, std::ostream& out) const {
    out << "frames " << stats["frames"] << ", sub-maps " << stats["submaps"] << ", lost "
        << stats["lost_frames"] << ", tracked fraction " << std::fixed << std::setprecision(3)
        << stats["tracked_fraction"].get<double>() << ", relocalisations " << stats["relocalisations"].size()
        << ", loops " << stats["loops"]["accepted"].get<int>()
        << " (learned: " << stats["loops"]["learned_accepted"].get<int>() << " of "
        << stats["loops"]["learned_candidates"].get<int>() << " candidates)"
        << ", " << std::fixed << std::setprecision(1) << stats["fps"].get<double>() << " fps, peak RSS "
        << std::setprecision(0) << stats["peak_rss_mb"].get<double>() << " MB\n";
    if (stats.contains("ate_rmse"))
      out << std::setprecision(4) << "ATE rmse " << stats["ate_rmse"].get<double>() << " m over the "
          << std::setprecision(1) << 100.0 * stats["tracked_fraction"].get<double>()
          << " % of frames with a known pose" << std::setprecision(4)
          << (stats.contains("rpe_trans_rmse")
                  ? ", RPE rmse " + std::to_string(stats["rpe_trans_rmse"].get<double>()) + " m"
                  : std::string())
          << "\n";
    if (stats.contains("ate_not_computed"))
      out << "ATE not computed (" << stats["ate_not_computed"].get<std::string>() << ")\n";
    if (stats.contains("drift_per_metre"))
      out << std::setprecision(4) << "drift per metre (RPE over 1 m of path) "
          << stats["drift_per_metre"]["rmse"].get<double>() << " m/m, " << std::setprecision(3)
          << stats["drift_per_metre"]["rotation_rmse_deg"].get<double>() << " deg/m\n";
    if (stats.contains("reconstruction"))
      out << "reconstruction mean distance " << stats["reconstruction"]["mean"].get<double>()
          << " m, completeness " << stats["reconstruction"]["completeness"].get<double>() << "\n";
    out << "outputs in " << settings_.out_dir << ": trajectory.txt lost_frames.txt "
        << (with_mesh ? "mesh.ply " : "") << "submaps.txt timing.csv stats.json config.yaml\n";
  }

  CLI::App* sub_ = nullptr;
  session::RunSettings settings_;  ///< the flags that are the run's settings as they are
  double max_map_gb_ = 0.0;        ///< --max-map-memory (GB); 0: default_max_map_memory()
  bool no_mesh_ = false;
  bool no_backend_ = false;     ///< into the config (pipeline.use_backend)
  bool localise_only_ = false;  ///< into the config (pipeline.localise_only)
  DatasetFlags flags_;
};

}  // namespace

std::unique_ptr<Command> make_run_command(CLI::App& app) {
  return std::make_unique<RunCommand>(app);
}

}  // namespace fdslam::app
