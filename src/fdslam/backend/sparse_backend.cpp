#include "fdslam/backend/sparse_backend.hpp"

#include <exception>
#include <string>

#include "fdslam/backend/backend_fields.hpp"
#include "fdslam/backend/local_problem.hpp"
#include "fdslam/core/error.hpp"
#include "fdslam/core/timer.hpp"

namespace fdslam::backend {

void SparseBackendConfig::validate() const {
  validate_fields("backend", *this);
}

namespace {

/// The feature map's pose refinement weighs depth as bundle adjustment does: one depth model, BaConfig's.
features::FeatureMapConfig map_config(const SparseBackendConfig& config) {
  features::FeatureMapConfig c = config.map;
  c.refinement.depth_sigma_factor = config.ba.depth_sigma_factor;
  return c;
}

}  // namespace

SparseBackend::SparseBackend(const PinholeCamera& camera, const SparseBackendConfig& config)
    : camera_(camera), config_(config), map_(camera, map_config(config)) {
  config_.validate();
  worker_ = std::thread([this] { run(); });
}

SparseBackend::~SparseBackend() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    queue_.clear();
  }
  cancel_ = true;  // a running solve stops at its next iteration
  wake_.notify_all();
  worker_.join();
}

void SparseBackend::submit(KeyframeJob job) {
  {
    std::lock_guard lock(mutex_);
    if (job.keyframe != next_keyframe_)
      throw InputError("SparseBackend::submit: keyframe " + std::to_string(job.keyframe) + " but expected " +
                       std::to_string(next_keyframe_));
    ++next_keyframe_;
    queue_.push_back(std::move(job));
  }
  wake_.notify_one();
}

void SparseBackend::request_global_ba() {
  {
    std::lock_guard lock(mutex_);
    global_ba_after_ = next_keyframe_;
  }
  wake_.notify_one();
}

void SparseBackend::finish() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return queue_.empty() && !busy_ && global_ba_after_ < 0; });
}

bool SparseBackend::latest_poses(std::vector<Pose>& poses, std::uint64_t& version) const {
  std::lock_guard lock(mutex_);
  if (version_ <= version) return false;
  poses = published_;
  version = version_;
  return true;
}

std::vector<KeyframeReport> SparseBackend::reports() const {
  std::lock_guard lock(mutex_);
  return reports_;
}

std::vector<std::string> SparseBackend::errors() const {
  std::lock_guard lock(mutex_);
  return errors_;
}

void SparseBackend::run() {
  for (;;) {
    KeyframeJob job;
    bool global = false;
    {
      std::unique_lock lock(mutex_);
      const auto global_due = [this] { return global_ba_after_ >= 0 && processed_ >= global_ba_after_; };
      wake_.wait(lock, [&] { return stop_ || !queue_.empty() || global_due(); });
      if (stop_) return;
      global = queue_.empty();  // a keyframe first: the global BA waits for the keyframes before it
      if (global) {
        global_ba_after_ = -1;
      } else {
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      busy_ = true;
    }
    std::string error;
    try {
      global ? global_ba() : process(job);
    } catch (const std::exception& e) {
      error =
          (global ? std::string("global bundle adjustment") : "keyframe " + std::to_string(job.keyframe)) +
          ": " + e.what();
    }
    {
      std::lock_guard lock(mutex_);
      if (!error.empty()) errors_.push_back(error);
      if (!global) ++processed_;
      busy_ = false;
    }
    idle_.notify_all();
  }
}

void SparseBackend::process(KeyframeJob& job) {
  KeyframeReport report;
  report.keyframe = job.keyframe;
  Stopwatch clock;
  const cv::Mat points = job.points();
  report.points_ms = clock.elapsed_ms();
  clock.reset();
  features::KeyframeFeatures features = features::extract_features(job.colour, points, config_.orb);
  report.features_ms = clock.elapsed_ms();

  // The keyframe starts where the odometry puts it relative to the (optimised) previous keyframe.
  Pose T_world_keyframe = job.T_previous_keyframe;
  if (job.keyframe > 0) {
    T_world_keyframe = map_.keyframes().back().T_world_keyframe * job.T_previous_keyframe;
    const double st = job.odometry_lost ? 1.0 : config_.odometry_sigma_translation;
    const double sr = job.odometry_lost ? 1.0 : config_.odometry_sigma_rotation;
    relative_.push_back({job.keyframe - 1, job.keyframe, job.T_previous_keyframe, st, sr});
  }
  clock.reset();
  report.stats = map_.add_keyframe(T_world_keyframe, std::move(features));
  report.association_ms = clock.elapsed_ms();

  const int n = static_cast<int>(map_.keyframes().size());
  int first_variable = n - config_.local_window;
  if (job.loop_constraints) {
    clock.reset();
    add_loop_constraints(job, report);
    if (report.loop_constraints > 0) first_variable = 1;
    report.loop_ms = clock.elapsed_ms();
  }
  bundle_adjust(first_variable, report);
  publish(report);
}

std::vector<Pose> SparseBackend::keyframe_poses() const {
  std::vector<Pose> poses;
  for (const auto& kf : map_.keyframes()) poses.push_back(kf.T_world_keyframe);
  return poses;
}

void SparseBackend::add_loop_constraints(const KeyframeJob& job, KeyframeReport& report) {
  for (const RelativePoseConstraint& c : job.loop_constraints(keyframe_poses())) {
    const int newest_from = job.odometry_lost ? job.keyframe - 1 : job.keyframe - 2;
    if (c.to != job.keyframe || c.from < 0 || c.from > newest_from)
      throw InputError("loop constraint " + std::to_string(c.from) + " -> " + std::to_string(c.to) +
                       " for keyframe " + std::to_string(job.keyframe) +
                       ": must link an older keyframe to it");
    relative_.push_back(c);
    ++report.loop_constraints;
    const features::LoopFusionStats fused = map_.fuse_loop(c.from, c.to, c.T_from_to);
    report.loop_fused_points += fused.merged + fused.added;
  }
}

void SparseBackend::global_ba() {
  KeyframeReport report;
  report.keyframe = -1;
  bundle_adjust(1, report);
  publish(report);
}

void SparseBackend::bundle_adjust(int first_variable, KeyframeReport& report) {
  const Stopwatch clock;
  MapProblem problem = make_problem(map_, relative_, first_variable, config_.feature_sigma_scale);
  report.ba_keyframes = static_cast<int>(problem.keyframe_ids.size());
  report.ba_points = static_cast<int>(problem.point_ids.size());
  report.ba_observations = static_cast<int>(problem.problem.observations.size());
  if (map_.keyframes().size() > 1) {
    const BaSummary summary = solve(problem.problem, config_.ba, &cancel_);
    apply_solution(problem, summary, map_);
    report.ba_usable = summary.usable;
    report.ba_outliers = summary.outliers;
    report.ba_rms_pixel = summary.rms_pixel_whitened;
    report.ba_rms_depth = summary.rms_depth_whitened;
  }
  report.ba_ms = clock.elapsed_ms();
}

void SparseBackend::publish(const KeyframeReport& report) {
  std::vector<Pose> poses = keyframe_poses();
  std::lock_guard lock(mutex_);
  published_ = std::move(poses);
  ++version_;
  reports_.push_back(report);
}

}  // namespace fdslam::backend
