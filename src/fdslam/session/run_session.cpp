#include "fdslam/session/run_session.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <memory>
#include <optional>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "fdslam/core/error.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/eval/stats.hpp"
#include "fdslam/io/ply.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/pipeline/dataset_fit.hpp"
#include "fdslam/pipeline/map_archive.hpp"
#include "fdslam/pipeline/map_memory.hpp"
#include "fdslam/pipeline/system.hpp"
#include "fdslam/place/descriptor_model.hpp"
#include "fdslam/report/run_report.hpp"
#include "fdslam/session/plausibility.hpp"
#include "fdslam/session/run_outputs.hpp"
#include "fdslam/session/run_stats.hpp"
#include "fdslam/session/signals.hpp"

namespace fdslam::session {
namespace {

/// The process's resident set now (MB).
double rss_mb() {
  return static_cast<double>(pipeline::current_rss_bytes()) / (1024.0 * 1024.0);
}

/// The process's peak RSS so far (MB), given its resident set now: the kernel's high-water mark lags the
/// resident set between its updates, so the peak is at least `now_mb`.
double peak_rss_mb(double now_mb = rss_mb()) {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return std::max(now_mb, static_cast<double>(usage.ru_maxrss) / 1024.0);  // Linux reports kilobytes
}

/// One run: its settings, and the per-frame memory it records for timing.csv.
class Session {
 public:
  Session(const RunSettings& settings, const RunConfig& config, const RunObserver& observer)
      : settings_(settings), config_(config), observer_(observer) {}

  RunResult run() {
    const auto dataset = io::open_dataset(settings_.dataset, config_.dataset);
    check_out_folder();
    const std::vector<std::size_t> frames = io::select_frames(settings_.selection, dataset->size());
    check_map_folders();
    RunConfig resolved = config_;
    const pipeline::DatasetFit fit = pipeline::fit_to_dataset(config_.pipeline, *dataset);
    if (!fit.info.empty()) spdlog::info("{}", fit.info);
    if (!fit.warning.empty()) spdlog::warn("{}", fit.warning);
    resolved.pipeline = fit.config;
    // The back-end describes each closed sub-map with libtorch while tracking runs: one intra-op thread
    // leaves the other core to the front-end (RedKitchen: 32.6 fps with 2, 40 fps without descriptors).
    place::set_inference_threads(1);
    auto owned = std::make_unique<pipeline::System>(resolved.pipeline, dataset->camera());
    pipeline::System& system = *owned;
    // A bad map is refused before any output is touched.
    const nlohmann::json loaded = settings_.map_dir.empty() ? nlohmann::json() : load_into(system);
    resolved.pipeline = system.config();  // what the run uses (a loaded map's voxels; no back-end localising)

    if (const std::string replaced = prepare_output_folder(settings_.out_dir); !replaced.empty())
      spdlog::info("{}", replaced);
    if (!settings_.save_map_dir.empty())
      if (const std::string replaced = prepare_map_folder(settings_.save_map_dir); !replaced.empty())
        spdlog::info("{}", replaced);
    spdlog::info("camera: {} ({}), distortion {}, depth x {}", dataset->camera().to_string(),
                 dataset->camera_source(), dataset->distortion().to_string(), dataset->depth_correction());
    check_plausibility(*dataset, frames, resolved.pipeline.tsdf, max_map_bytes());
    if (config_.config_text)
      io::write_text_file(settings_.out_dir + "/config.yaml", config_.config_text(resolved.pipeline));
    const TrackOutcome outcome = track_all(*dataset, frames, system);
    const Stopwatch wait;
    // The back-end's last keyframe and global bundle adjustment; sub-maps take their optimised poses. A run
    // stopped early skips them: the last sub-map's loop search extracts its whole cloud (a map past the
    // memory limit: 46 s and 2.5x its memory at 0.5 mm voxels).
    system.finish(outcome.stop.empty() ? pipeline::System::Finish::Complete
                                       : pipeline::System::Finish::Prompt);
    const double backend_wait_s = wait.elapsed_ms() / 1000.0;
    warn_of_unanchored(system);

    const nlohmann::json saved =
        settings_.save_map_dir.empty() ? nlohmann::json() : save_the_map(system, dataset->camera());
    RunResult result;
    result.out_dir = settings_.out_dir;
    result.trajectory = system.trajectory();
    result.frames = system.frames();
    write_progress_files(system);
    io::write_text_file(settings_.out_dir + "/submaps.txt", submaps_text(system));
    nlohmann::json stats = run_summary(system, settings_.dataset);
    if (const std::string e = stats["map_memory"]["spill_error"]; !e.empty())
      spdlog::warn("sub-maps could not be spilled to disk, they stayed compact in memory: {}", e);
    if (const auto short_of_budget = stats["map_memory"]["short_of_budget"].get<std::size_t>())
      spdlog::warn(
          "the process needed more than pipeline.map_memory.budget_mb ({} MiB, with room to decode sub-maps) "
          "with every closed sub-map on disk ({} times): a budget that low cannot be kept (smaller sub-maps "
          "or a coarser voxel_size need less)",
          system.config().map_memory.budget_mb, short_of_budget);
    if (!saved.is_null()) stats["saved_map"] = saved;
    if (!loaded.is_null()) {
      stats["loaded_map"] = loaded;
      stats["loaded_map"]["relocalised"] = system.found_loaded_map();
    }
    result.verdict = judge(system, frames.size(), outcome, result.trajectory.size(), stats);
    if (resolved.pipeline.use_backend) stats["backend"] = backend_json(system, backend_wait_s);
    result.mesh_written = settings_.mesh && result.verdict.status != RunStatus::Interrupted;
    const TriangleMesh mesh = result.mesh_written ? export_mesh(system, stats) : TriangleMesh{};
    stats["peak_rss_mb_before_evaluation"] = peak_rss_mb();
    owned.reset();  // the system's frames and keyframes go back to the heap before the evaluation's trees
    result.evaluation = evaluate(*dataset, frames, result.trajectory, mesh, resolved, stats);
    stats["peak_rss_mb"] = peak_rss_mb();
    io::write_text_file_atomically(settings_.out_dir + "/stats.json", stats.dump(2) + "\n");
    result.stats = std::move(stats);
    if (settings_.report) result.report_path = write_the_report();
    return result;
  }

 private:
  /// The output folder is not the data set's.
  void check_out_folder() const {
    std::error_code ec;
    if (std::filesystem::equivalent(settings_.dataset, settings_.out_dir, ec))
      throw InputError("--out " + settings_.out_dir +
                       " is the data-set folder; the run would overwrite its files (groundtruth.txt among "
                       "them): choose another output folder");
  }

  /// The map folders against the output folder and each other, and the settings that need them.
  void check_map_folders() const {
    std::error_code ec;
    if (!settings_.save_map_dir.empty() &&
        std::filesystem::equivalent(settings_.save_map_dir, settings_.out_dir, ec))
      throw InputError("--save-map " + settings_.save_map_dir +
                       " is the --out folder: give the map its own folder");
    if (!settings_.save_map_dir.empty() && !settings_.map_dir.empty() &&
        std::filesystem::equivalent(settings_.save_map_dir, settings_.map_dir, ec))
      throw InputError("--save-map " + settings_.save_map_dir +
                       " is the --map folder: save the extended map into another folder (the loaded map "
                       "then stays whole whatever happens to this run)");
    if (config_.pipeline.localise_only && settings_.map_dir.empty())
      throw InputError("--localise-only needs --map DIR: the saved map to localise in");
    if (config_.pipeline.localise_only && !settings_.save_map_dir.empty())
      throw InputError("--localise-only leaves the map as it is: there is no new map for --save-map");
  }

  /// load_map from --map into the system (adopt_map); returns its figures for stats.json and logs them.
  /// The sub-maps this run adds take the map's voxel size and truncation (a config that differs is said).
  nlohmann::json load_into(pipeline::System& system) const {
    const Stopwatch clock;
    const map::TsdfConfig asked = system.config().tsdf;
    pipeline::MapArchive archive = pipeline::load_map(settings_.map_dir, asked);
    const std::string dataset = archive.dataset;
    const std::size_t submaps = system.adopt_map(std::move(archive));
    const double seconds = clock.elapsed_ms() / 1000.0;
    const map::TsdfConfig& used = system.config().tsdf;
    if (used.voxel_size != asked.voxel_size || used.truncation != asked.truncation)
      spdlog::warn(
          "the map in {} has {} m voxels and a {} m truncation, the config {} m and {} m: the map's apply",
          settings_.map_dir, used.voxel_size, used.truncation, asked.voxel_size, asked.truncation);
    const double memory_mb = double(system.map_memory_bytes()) / (1024.0 * 1024.0);
    spdlog::info("map loaded from {}: {} sub-maps ({:.1f} MB in memory) in {:.2f} s", settings_.map_dir,
                 submaps, memory_mb, seconds);
    return {{"folder", settings_.map_dir},
            {"dataset", dataset},
            {"submaps", submaps},
            {"memory_mb", memory_mb},
            {"seconds", seconds}};
  }

  /// The data-set folder as saved maps record it (absolute, normalised).
  std::string dataset_path() const { return std::filesystem::weakly_canonical(settings_.dataset).string(); }

  /// report.html into the output folder; "" with a warning when it cannot be written (the run's own verdict
  /// and exit code stand).
  std::string write_the_report() const {
    try {
      return report::write_report(settings_.out_dir).path;
    } catch (const InputError& e) {
      spdlog::warn("report.html not written: {}", e.what());
      return "";
    }
  }

  /// save_map into --save-map; returns its figures for stats.json and logs them.
  nlohmann::json save_the_map(const pipeline::System& system, const PinholeCamera& camera) const {
    const Stopwatch clock;
    const std::uintmax_t bytes =
        pipeline::save_map(system.submaps(), camera, settings_.save_map_dir, {}, dataset_path());
    const double seconds = clock.elapsed_ms() / 1000.0;
    const double disk_mb = double(bytes) / (1024.0 * 1024.0);
    const double memory_mb = double(system.map_memory_bytes()) / (1024.0 * 1024.0);
    spdlog::info("map saved to {}: {} sub-maps, {:.1f} MB on disk ({:.1f} MB in memory) in {:.2f} s",
                 settings_.save_map_dir, system.submaps().size(), disk_mb, memory_mb, seconds);
    return {{"folder", settings_.save_map_dir},
            {"submaps", system.submaps().size()},
            {"disk_mb", disk_mb},
            {"memory_mb", memory_mb},
            {"seconds", seconds}};
  }

  void warn_of_unanchored(const pipeline::System& system) const {
    if (system.loaded_submaps() > 0 && !system.found_loaded_map())
      spdlog::warn(
          "the run never relocalised into the map loaded from {}: its frames have no pose in the map's "
          "frame (lost_frames.txt lists them)",
          settings_.map_dir);
    else if (const std::size_t n = unanchored_submaps(system))
      spdlog::warn(
          "{} sub-maps were never relocalised into the map: their frames are left out of "
          "trajectory.txt and the mesh (lost_frames.txt lists them)",
          n);
    if (system.largest_map_kept())
      spdlog::warn(
          "the part of the run before a loss was smaller than a part after it that never "
          "relocalised into it: the larger part is the map (its first keyframe is the world frame)");
  }

  /// The map-memory limit (bytes): RunSettings::max_map_bytes or default_max_map_memory().
  double max_map_bytes() const {
    return settings_.max_map_bytes > 0.0 ? settings_.max_map_bytes : default_max_map_memory();
  }

  /// Warnings for a camera or depth no RGB-D camera gives, and a refusal (InputError) of settings under
  /// which the first selected frame's map alone would take half of `max_map_bytes`.
  static void check_plausibility(const io::Dataset& dataset, const std::vector<std::size_t>& frames,
                                 const map::TsdfConfig& tsdf, double max_map_bytes) {
    if (frames.empty()) return;
    for (const std::string& w : dataset.warnings()) spdlog::warn("{}", w);
    const RgbdFrame first = dataset.frame(frames.front());
    for (const std::string& w :
         plausibility_warnings({dataset.camera(), dataset.depth_scale(), median_valid_depth(first.depth)}))
      spdlog::warn("{}", w);
    refuse_exploding_map(first.depth, dataset.camera(), tsdf, 0.5 * max_map_bytes, first.depth_path);
  }

  /// How the frame loop ended.
  struct TrackOutcome {
    std::size_t skipped = 0;  ///< bad frames skipped (--skip-bad-frames)
    std::string stop;         ///< why it stopped before the end ("" when it did not)
  };

  /// Every selected frame through the system, with progress, the outputs so far rewritten every
  /// kWriteEvery frames, and a clean stop on SIGINT / SIGTERM, (without --skip-bad-frames) a bad frame, or a
  /// map grown past max_map_bytes().
  TrackOutcome track_all(const io::Dataset& dataset, const std::vector<std::size_t>& frames,
                         pipeline::System& system) {
    constexpr std::size_t kWriteEvery = 100;
    const double memory_limit = max_map_bytes();
    if (observer_.tracking_started) observer_.tracking_started(frames.size());
    std::optional<StopRequest> stop;
    if (settings_.stop_on_signals) stop.emplace();
    TrackOutcome outcome;
    std::vector<double> recent;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      if (stop && stop->requested()) {
        outcome.stop = "stopped by signal " + std::to_string(stop->signal()) + " (" +
                       (stop->signal() == SIGINT ? "Ctrl-C" : "SIGTERM") + ")";
        break;
      }
      if (observer_.stop)
        if (std::string reason = observer_.stop(); !reason.empty()) {
          outcome.stop = std::move(reason);
          break;
        }
      RgbdFrame frame;
      try {
        frame = dataset.frame(frames[i]);
      } catch (const InputError& e) {
        if (!settings_.skip_bad_frames) {
          outcome.stop = "frame " + std::to_string(frames[i]) + " could not be read: " + e.what() +
                         " (--skip-bad-frames skips such frames)";
          break;
        }
        spdlog::warn("skipping frame {}: {}", frames[i], e.what());
        ++outcome.skipped;
        continue;
      }
      const auto& record = system.process(frame);
      recent.push_back(record.timing.total);
      if (recent.size() > 30) recent.erase(recent.begin());
      const double fps = 1000.0 / std::max(1e-3, eval::mean(recent));  // throughput: frames that skip the
                                                                       // ray-cast are cheaper than the rest
      char extra[96];
      std::snprintf(extra, sizeof(extra), "%.1f fps, %zu sub-maps, %zu lost", fps, system.submaps().size(),
                    system.lost_frames());
      if (observer_.frame_done) observer_.frame_done(i + 1, extra);
      const double bytes = double(system.map_memory_bytes());
      const double now_mb = rss_mb();  // one reading for both columns, before timing.csv is written
      memory_.push_back({now_mb, peak_rss_mb(now_mb), bytes / (1024.0 * 1024.0)});
      if ((i + 1) % kWriteEvery == 0) write_progress_files(system);
      if (bytes > memory_limit) {
        outcome.stop = fmt::format(
            "the map takes {:.3g} GB after {} frames, over the {:.3g} GB allowed (--max-map-memory; a "
            "coarser pipeline.tsdf.voxel_size or a smaller truncation takes less)",
            bytes / 1e9, i + 1, memory_limit / 1e9);
        break;
      }
    }
    if (observer_.tracking_finished) observer_.tracking_finished();
    if (!outcome.stop.empty()) spdlog::warn("{}: writing the outputs of the frames so far", outcome.stop);
    return outcome;
  }

  /// trajectory.txt, lost_frames.txt and timing.csv of the frames so far, each replaced whole (a run
  /// killed at any moment leaves readable files).
  void write_progress_files(const pipeline::System& system) const {
    io::write_text_file_atomically(settings_.out_dir + "/trajectory.txt",
                                   io::format_tum_trajectory(system.trajectory()));
    io::write_text_file_atomically(settings_.out_dir + "/lost_frames.txt", lost_frames_text(system));
    io::write_text_file_atomically(settings_.out_dir + "/timing.csv", timing_csv(system.frames(), memory_));
  }

  /// The verdict, recorded in stats.json (`status`, `status_reasons`).
  static RunVerdict judge(const pipeline::System& system, std::size_t selected, const TrackOutcome& outcome,
                          std::size_t with_pose, nlohmann::json& stats) {
    RunFacts facts;
    facts.frames_selected = selected;
    facts.frames_processed = system.frames().size();
    facts.frames_with_pose = with_pose;
    for (const auto& f : system.frames())
      facts.frames_without_depth += f.lost_reason == odometry::LostReason::NoDepth ? 1 : 0;
    facts.stop_reason = outcome.stop;
    const RunVerdict verdict = judge_run(facts);
    stats["status"] = to_string(verdict.status);
    stats["status_reasons"] = verdict.reasons;
    stats["frames_selected"] = selected;
    stats["frames_without_depth"] = facts.frames_without_depth;
    stats["skipped_frames"] = outcome.skipped;
    return verdict;
  }

  TriangleMesh export_mesh(pipeline::System& system, nlohmann::json& stats) const {
    const Stopwatch clock;
    const map::TsdfVolume global = system.release_into_global();  // the sub-maps are not needed after it
    stats["global_map_memory_mb"] = static_cast<double>(global.memory_bytes()) / (1024.0 * 1024.0);
    const auto mesh = global.extract_mesh();
    io::write_ply(settings_.out_dir + "/mesh.ply", mesh);
    stats["fusion_s"] = clock.elapsed_ms() / 1000.0;
    stats["mesh_triangles"] = mesh.triangles.size();
    return mesh;
  }

  /// The run against the data set's ground truth (when at least 3 of its frames have one):
  /// groundtruth.txt, the relocalisation and loop checks, ATE, RPE, drift and the reconstruction error
  /// (eval::evaluate_run) into stats.json; nullopt without ground truth.
  std::optional<eval::RunEvaluation> evaluate(const io::Dataset& dataset,
                                              const std::vector<std::size_t>& frames,
                                              const std::vector<io::StampedPose>& trajectory,
                                              const TriangleMesh& mesh, const RunConfig& config,
                                              nlohmann::json& stats) const {
    const std::vector<io::StampedPose> groundtruth = eval::ground_truth_of(dataset, frames);
    if (groundtruth.size() < 3) return std::nullopt;
    io::write_tum_trajectory(settings_.out_dir + "/groundtruth.txt", groundtruth);
    // A loaded map's keyframe indices are its own data set's: checked only when that is this one.
    const bool foreign_map = stats.contains("loaded_map") && stats["loaded_map"]["dataset"] != dataset_path();
    const int unchecked = foreign_map ? stats["loaded_submaps"].get<int>() : 0;
    stats["false_relocalisations"] = check_against_ground_truth(dataset, stats["relocalisations"], unchecked);
    stats["false_loops"] = check_against_ground_truth(dataset, stats["loops"]["candidates"], unchecked);
    stats["false_relocalisation_candidates"] =
        check_against_ground_truth(dataset, stats["relocalisation_candidates"], unchecked);
    check_against_ground_truth(dataset, stats["refused_relocalisations"], unchecked);
    const std::string gt_mesh_path = dataset.root() + "/scene_mesh.ply";
    std::optional<TriangleMesh> gt_mesh;
    if (!mesh.vertices.empty() && std::filesystem::exists(gt_mesh_path)) gt_mesh = io::read_ply(gt_mesh_path);
    const eval::RunEvaluation e = eval::evaluate_run(
        groundtruth, trajectory, mesh, gt_mesh ? &*gt_mesh : nullptr, {config.ate, config.rpe, config.recon});
    if (!e.ate_not_computed.empty()) spdlog::warn("ATE not computed: {}", e.ate_not_computed);
    if (!e.rpe_not_computed.empty()) spdlog::warn("RPE not computed: {}", e.rpe_not_computed);
    if (e.ate && !e.drift_per_metre)
      spdlog::info("drift per metre not computed: the path is too short for pairs 1 m apart");
    add_evaluation(e, stats);
    return e;
  }

  const RunSettings& settings_;
  const RunConfig& config_;
  const RunObserver& observer_;
  std::vector<FrameMemory> memory_;  ///< per processed frame (timing.csv)
};

}  // namespace

RunResult run_session(const RunSettings& settings, const RunConfig& config, const RunObserver& observer) {
  return Session(settings, config, observer).run();
}

}  // namespace fdslam::session
