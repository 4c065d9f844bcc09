// fdslam run DATASET --out DIR: the SLAM pipeline on a data set, with its outputs and evaluation.
#include <sys/resource.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "fdslam/app/command.hpp"
#include "fdslam/app/plausibility.hpp"
#include "fdslam/app/progress.hpp"
#include "fdslam/app/report.hpp"
#include "fdslam/app/run_outputs.hpp"
#include "fdslam/app/run_stats.hpp"
#include "fdslam/app/run_verdict.hpp"
#include "fdslam/app/signals.hpp"
#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/eval/stats.hpp"
#include "fdslam/io/frame_selection.hpp"
#include "fdslam/io/ply.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/pipeline/dataset_fit.hpp"
#include "fdslam/pipeline/map_archive.hpp"
#include "fdslam/pipeline/map_memory.hpp"
#include "fdslam/pipeline/system.hpp"
#include "fdslam/place/descriptor_model.hpp"
#include "fdslam/report/run_report.hpp"

namespace fdslam::app {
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
    sub_->add_option("DATASET", folder_,
                     "Data-set folder (TUM, ICL-NUIM, 7-Scenes, ScanNet or 'fdslam synth' output)")
        ->required();
    sub_->add_option("--out", out_dir_, "Output folder (default out/run)");
    sub_->add_option("--frames", selection_.ranges,
                     "Frame index ranges to run, half-open and in order, e.g. 0:400,650:1000 (a kidnapped "
                     "camera); END may be left out (default all)");
    sub_->add_option("--stride", selection_.stride,
                     "Keep every N-th frame of the selection (a fast camera; default 1)")
        ->check(positive_number());
    sub_->add_option("--max-frames", selection_.max_frames,
                     "Process at most this many frames of the selection (default all)")
        ->check(positive_number());
    sub_->add_option("--max-map-memory", max_map_gb_,
                     "Stop the run (writing its outputs, exit 4) when the map takes more than this many GB; "
                     "a first frame whose map alone would take half of it is refused (default a quarter "
                     "of the physical memory)")
        ->check(positive_number());
    sub_->add_option("--save-map", save_map_dir_,
                     "Also save the map into this folder (sub-map TSDFs, poses, keyframes; an earlier saved "
                     "map there is replaced), for a later session");
    sub_->add_option("--map", map_dir_,
                     "Start inside a map saved by --save-map: the run relocalises into it (from its first "
                     "frames, or when it sees a known place) and extends it; --save-map saves the extended "
                     "map (into another folder)");
    sub_->add_flag("--localise-only", localise_only_,
                   "With --map: track in the saved map without changing it (no integration, no new "
                   "sub-maps, no back-end); lost frames are relocalised against its keyframes");
    sub_->add_flag("--report", report_,
                   "Also write report.html into --out at the end (as 'fdslam report'): plots, figures and a "
                   "3-D view of the mesh, in one page that opens from disk");
    sub_->add_flag("--no-mesh", no_mesh_, "Skip global fusion and mesh export");
    sub_->add_flag("--skip-bad-frames", skip_bad_frames_,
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
    const auto dataset = io::open_dataset(folder_, config.dataset);
    std::error_code ec;
    if (std::filesystem::equivalent(folder_, out_dir_, ec))
      throw InputError("--out " + out_dir_ + " is the data-set folder; the run would overwrite its files (" +
                       "groundtruth.txt among them): choose another output folder");
    const std::vector<std::size_t> frames = io::select_frames(selection_, dataset->size());
    if (!save_map_dir_.empty() && std::filesystem::equivalent(save_map_dir_, out_dir_, ec))
      throw InputError("--save-map " + save_map_dir_ + " is the --out folder: give the map its own folder");
    if (!save_map_dir_.empty() && !map_dir_.empty() &&
        std::filesystem::equivalent(save_map_dir_, map_dir_, ec))
      throw InputError("--save-map " + save_map_dir_ +
                       " is the --map folder: save the extended map into another folder (the loaded map "
                       "then stays whole whatever happens to this run)");
    if (config.pipeline.localise_only && map_dir_.empty())
      throw InputError("--localise-only needs --map DIR: the saved map to localise in");
    if (config.pipeline.localise_only && !save_map_dir_.empty())
      throw InputError("--localise-only leaves the map as it is: there is no new map for --save-map");
    AppConfig resolved = config;
    const pipeline::DatasetFit fit = pipeline::fit_to_dataset(config.pipeline, *dataset);
    if (!fit.info.empty()) spdlog::info("{}", fit.info);
    if (!fit.warning.empty()) spdlog::warn("{}", fit.warning);
    resolved.pipeline = fit.config;
    // The back-end describes each closed sub-map with libtorch while tracking runs: one intra-op thread
    // leaves the other core to the front-end (RedKitchen: 32.6 fps with 2, 40 fps without descriptors).
    place::set_inference_threads(1);
    auto owned = std::make_unique<pipeline::System>(resolved.pipeline, dataset->camera());
    pipeline::System& system = *owned;
    // A bad map is refused before any output is touched.
    const nlohmann::json loaded = map_dir_.empty() ? nlohmann::json() : load_into(system);
    resolved.pipeline = system.config();  // what the run uses (a loaded map's voxels; no back-end localising)

    if (const std::string replaced = prepare_output_folder(out_dir_); !replaced.empty())
      spdlog::info("{}", replaced);
    if (!save_map_dir_.empty())
      if (const std::string replaced = prepare_map_folder(save_map_dir_); !replaced.empty())
        spdlog::info("{}", replaced);
    spdlog::info("camera: {} ({}), distortion {}, depth x {}", dataset->camera().to_string(),
                 dataset->camera_source(), dataset->distortion().to_string(), dataset->depth_correction());
    check_plausibility(*dataset, frames, resolved.pipeline.tsdf, max_map_bytes());
    io::write_text_file(out_dir_ + "/config.yaml", to_yaml(resolved));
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
        save_map_dir_.empty() ? nlohmann::json() : save_the_map(system, dataset->camera());
    const auto trajectory = system.trajectory();
    write_progress_files(system);
    io::write_text_file(out_dir_ + "/submaps.txt", submaps_text(system));
    nlohmann::json stats = run_summary(system, folder_);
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
    const RunVerdict verdict = judge(system, frames.size(), outcome, trajectory.size(), stats);
    if (resolved.pipeline.use_backend) stats["backend"] = backend_json(system, backend_wait_s);
    const bool mesh_wanted = !no_mesh_ && verdict.status != RunStatus::Interrupted;
    const TriangleMesh mesh = mesh_wanted ? export_mesh(system, stats) : TriangleMesh{};
    stats["peak_rss_mb_before_evaluation"] = peak_rss_mb();
    owned.reset();  // the system's frames and keyframes go back to the heap before the evaluation's trees
    evaluate(*dataset, frames, trajectory, mesh, resolved, stats);
    stats["peak_rss_mb"] = peak_rss_mb();
    io::write_text_file_atomically(out_dir_ + "/stats.json", stats.dump(2) + "\n");
    print_summary(stats, mesh_wanted, out);
    if (report_) write_the_report(out);
    print_verdict(verdict, out);
    return verdict.exit_code();
  }

 private:
  /// load_map from --map into the system (adopt_map); returns its figures for stats.json and logs them.
  /// The sub-maps this run adds take the map's voxel size and truncation (a config that differs is said).
  nlohmann::json load_into(pipeline::System& system) const {
    const Stopwatch clock;
    const map::TsdfConfig asked = system.config().tsdf;
    pipeline::MapArchive archive = pipeline::load_map(map_dir_, asked);
    const std::string dataset = archive.dataset;
    const std::size_t submaps = system.adopt_map(std::move(archive));
    const double seconds = clock.elapsed_ms() / 1000.0;
    const map::TsdfConfig& used = system.config().tsdf;
    if (used.voxel_size != asked.voxel_size || used.truncation != asked.truncation)
      spdlog::warn(
          "the map in {} has {} m voxels and a {} m truncation, the config {} m and {} m: the map's apply",
          map_dir_, used.voxel_size, used.truncation, asked.voxel_size, asked.truncation);
    const double memory_mb = double(system.map_memory_bytes()) / (1024.0 * 1024.0);
    spdlog::info("map loaded from {}: {} sub-maps ({:.1f} MB in memory) in {:.2f} s", map_dir_, submaps,
                 memory_mb, seconds);
    return {{"folder", map_dir_},
            {"dataset", dataset},
            {"submaps", submaps},
            {"memory_mb", memory_mb},
            {"seconds", seconds}};
  }

  /// The data-set folder as saved maps record it (absolute, normalised).
  std::string dataset_path() const { return std::filesystem::weakly_canonical(folder_).string(); }

  /// report.html into --out. A report that cannot be written is a warning: the run's own verdict and exit
  /// code stand.
  void write_the_report(std::ostream& out) const {
    try {
      out << "report: " + report::write_report(out_dir_).path + "\n";
    } catch (const InputError& e) {
      spdlog::warn("report.html not written: {}", e.what());
    }
  }

  /// save_map into --save-map; returns its figures for stats.json and logs them.
  nlohmann::json save_the_map(const pipeline::System& system, const PinholeCamera& camera) const {
    const Stopwatch clock;
    const std::uintmax_t bytes =
        pipeline::save_map(system.submaps(), camera, save_map_dir_, {}, dataset_path());
    const double seconds = clock.elapsed_ms() / 1000.0;
    const double disk_mb = double(bytes) / (1024.0 * 1024.0);
    const double memory_mb = double(system.map_memory_bytes()) / (1024.0 * 1024.0);
    spdlog::info("map saved to {}: {} sub-maps, {:.1f} MB on disk ({:.1f} MB in memory) in {:.2f} s",
                 save_map_dir_, system.submaps().size(), disk_mb, memory_mb, seconds);
    return {{"folder", save_map_dir_},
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
          map_dir_);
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

  /// The map-memory limit (bytes): --max-map-memory or default_max_map_memory().
  double max_map_bytes() const { return max_map_gb_ > 0.0 ? max_map_gb_ * 1e9 : default_max_map_memory(); }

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
    ProgressBar bar("tracking", frames.size());
    const StopRequest stop;
    TrackOutcome outcome;
    std::vector<double> recent;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      if (stop.requested()) {
        outcome.stop = "stopped by signal " + std::to_string(stop.signal()) + " (" +
                       (stop.signal() == SIGINT ? "Ctrl-C" : "SIGTERM") + ")";
        break;
      }
      RgbdFrame frame;
      try {
        frame = dataset.frame(frames[i]);
      } catch (const InputError& e) {
        if (!skip_bad_frames_) {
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
      bar.update(i + 1, extra);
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
    bar.finish();
    if (!outcome.stop.empty()) spdlog::warn("{}: writing the outputs of the frames so far", outcome.stop);
    return outcome;
  }

  /// trajectory.txt, lost_frames.txt and timing.csv of the frames so far, each replaced whole (a run
  /// killed at any moment leaves readable files).
  void write_progress_files(const pipeline::System& system) const {
    io::write_text_file_atomically(out_dir_ + "/trajectory.txt",
                                   io::format_tum_trajectory(system.trajectory()));
    io::write_text_file_atomically(out_dir_ + "/lost_frames.txt", lost_frames_text(system));
    io::write_text_file_atomically(out_dir_ + "/timing.csv", timing_csv(system.frames(), memory_));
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

  static void print_verdict(const RunVerdict& verdict, std::ostream& out) {
    if (verdict.status == RunStatus::Ok) return;
    std::string line = verdict.status == RunStatus::Failed ? "RUN FAILED" : "RUN INTERRUPTED";
    for (std::size_t i = 0; i < verdict.reasons.size(); ++i) line += (i ? "; " : ": ") + verdict.reasons[i];
    out << line << "\n";
    spdlog::error("{} (exit code {})", line, verdict.exit_code());
  }

  TriangleMesh export_mesh(pipeline::System& system, nlohmann::json& stats) const {
    const Stopwatch clock;
    const map::TsdfVolume global = system.release_into_global();  // the sub-maps are not needed after it
    stats["global_map_memory_mb"] = static_cast<double>(global.memory_bytes()) / (1024.0 * 1024.0);
    const auto mesh = global.extract_mesh();
    io::write_ply(out_dir_ + "/mesh.ply", mesh);
    stats["fusion_s"] = clock.elapsed_ms() / 1000.0;
    stats["mesh_triangles"] = mesh.triangles.size();
    return mesh;
  }

  /// The run against the data set's ground truth (when at least 3 of its frames have one):
  /// groundtruth.txt, the relocalisation and loop checks, ATE, RPE, drift and the reconstruction error
  /// (eval::evaluate_run) into stats.json.
  void evaluate(const io::Dataset& dataset, const std::vector<std::size_t>& frames,
                const std::vector<io::StampedPose>& trajectory, const TriangleMesh& mesh,
                const AppConfig& config, nlohmann::json& stats) const {
    const std::vector<io::StampedPose> groundtruth = eval::ground_truth_of(dataset, frames);
    if (groundtruth.size() < 3) return;
    io::write_tum_trajectory(out_dir_ + "/groundtruth.txt", groundtruth);
    // A loaded map's keyframe indices are its own data set's: checked only when that is this one.
    const bool foreign_map = stats.contains("loaded_map") && stats["loaded_map"]["dataset"] != dataset_path();
    const int unchecked = foreign_map ? stats["loaded_submaps"].get<int>() : 0;
    stats["false_relocalisations"] = check_against_ground_truth(dataset, stats["relocalisations"], unchecked);
    stats["false_loops"] = check_against_ground_truth(dataset, stats["loops"]["candidates"], unchecked);
    stats["false_relocalisation_candidates"] =
        check_against_ground_truth(dataset, stats["relocalisation_candidates"], unchecked);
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
    out << "outputs in " << out_dir_ << ": trajectory.txt lost_frames.txt " << (with_mesh ? "mesh.ply " : "")
        << "submaps.txt timing.csv stats.json config.yaml\n";
  }

  CLI::App* sub_ = nullptr;
  std::string folder_, out_dir_ = "out/run";
  io::FrameSelection selection_;
  std::string save_map_dir_;  ///< --save-map ("": none)
  std::string map_dir_;       ///< --map ("": none)
  double max_map_gb_ = 0.0;   ///< --max-map-memory (GB); 0: default_max_map_memory()
  bool no_mesh_ = false;
  bool skip_bad_frames_ = false;
  bool no_backend_ = false;
  bool localise_only_ = false;
  bool report_ = false;
  std::vector<FrameMemory> memory_;  ///< per processed frame (timing.csv)
  DatasetFlags flags_;
};

}  // namespace

std::unique_ptr<Command> make_run_command(CLI::App& app) {
  return std::make_unique<RunCommand>(app);
}

}  // namespace fdslam::app
