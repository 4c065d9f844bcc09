#pragma once
// The sparse back-end: a worker thread that, for each closed sub-map's keyframe, extracts ORB features
// with depth from a ray-cast of the sub-map, associates them with the feature map, runs local bundle
// adjustment over the recent keyframes with the dense odometry's relative poses, and publishes the
// optimised keyframe (= sub-map) poses. The front-end never waits for it: submit() queues a job and
// latest_poses() copies what was last published.
//
// Thread-safety: all public members may be called from any thread; the feature map is touched only by the
// worker. The job's `points` callable runs on the worker thread and must be safe to run concurrently with
// the caller (fdslam: a const ray-cast of a sub-map nobody writes to any more).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "fdslam/backend/bundle_adjustment.hpp"
#include "fdslam/features/feature_map.hpp"

namespace fdslam::backend {

struct SparseBackendConfig {
  features::OrbConfig orb;
  features::FeatureMapConfig map;
  BaConfig ba;
  int local_window = 5;         ///< free keyframes in local BA (the newest ones); keyframe 0 is always fixed
  bool final_global_ba = true;  ///< the pipeline runs a global BA at the end of a sequence
  /// Sigmas of the dense odometry's relative pose between consecutive keyframes (sub-maps ~1 m apart).
  /// Dense odometry is far better conditioned than ~100-400 ORB matches between keyframes 1 m apart, so
  /// the sigmas are tight (measurements: docs/records/defaults.md).
  double odometry_sigma_translation = 0.005;  ///< m
  double odometry_sigma_rotation = 0.002;     ///< rad (0.11 deg)
  /// Bundle adjustment weighs keypoint observations with sigma_px = feature_sigma_scale * 1.2^octave (and
  /// the depth sigma, which grows with it): a keyframe's points come from one sub-map's surface, so their
  /// errors are correlated and count for less than their spread says (docs/records/defaults.md).
  double feature_sigma_scale = 10.0;

  void validate() const;
};

/// One closed sub-map's keyframe.
struct KeyframeJob {
  int keyframe = 0;  ///< 0, 1, 2, ... in submission order (the sub-map id)
  /// Dense odometry from the previous keyframe: T_previous_keyframe. Keyframe 0 is placed at this pose
  /// (the world origin: identity).
  Pose T_previous_keyframe = Pose::Identity();
  /// The keyframe started because tracking was lost: its relative pose is a guess and enters bundle
  /// adjustment with sigmas of 1 m / 1 rad.
  bool odometry_lost = false;
  cv::Mat colour;                   ///< CV_8UC3 RGB keyframe image
  std::function<cv::Mat()> points;  ///< CV_32FC3 p_camera of the keyframe's pixels (run on the worker)
  /// Optional, run on the worker after the keyframe joins the map: given the current T_world_keyframe of
  /// keyframes 0..keyframe, relative poses between this keyframe (`to`) and older ones (`from` <
  /// keyframe - 1, or <= keyframe - 1 when odometry_lost: relocalisation), e.g. dense alignments to older
  /// sub-maps. When it returns any, all keyframes but the first are optimised (a loop spans more than the
  /// local window).
  std::function<std::vector<RelativePoseConstraint>(const std::vector<Pose>&)> loop_constraints;
};

/// What the back-end did for one keyframe (milliseconds on the worker thread).
struct KeyframeReport {
  int keyframe = 0;  ///< -1: a global bundle adjustment (request_global_ba)
  features::KeyframeStats stats;
  int ba_keyframes = 0, ba_points = 0, ba_observations = 0, ba_outliers = 0;
  bool ba_usable = false;
  double ba_rms_pixel = 0.0, ba_rms_depth = 0.0;  ///< BaSummary::rms_pixel_whitened / rms_depth_whitened
  int loop_constraints = 0;  ///< relative poses to older keyframes that loop_constraints returned
  /// Feature points that those constraints tied across their two keyframes (FeatureMap::fuse_loop: merged
  /// or added observations).
  int loop_fused_points = 0;
  double points_ms = 0.0, features_ms = 0.0, association_ms = 0.0, loop_ms = 0.0, ba_ms = 0.0;
};

class SparseBackend {
 public:
  SparseBackend(const PinholeCamera& camera, const SparseBackendConfig& config = {});
  /// Drops pending jobs, cancels a running bundle adjustment (Ceres stops at its next iteration; the map
  /// keeps its previous state), waits for the running job and joins the worker.
  ~SparseBackend();
  SparseBackend(const SparseBackend&) = delete;
  SparseBackend& operator=(const SparseBackend&) = delete;

  /// Queues a job (keyframes must come in order 0, 1, 2, ...; throws InputError otherwise). Never waits.
  void submit(KeyframeJob job);
  /// Queues a global bundle adjustment (every keyframe but the first free) after the submitted keyframes:
  /// the entry point for loop closures, and the end of a sequence. Never waits.
  void request_global_ba();
  /// Blocks until every submitted job is done (end of a sequence).
  void finish();
  /// Copies the published T_world_keyframe of keyframes 0..n-1 into `poses` when their version is newer
  /// than `version` (then updates it) and returns true; else returns false and leaves both alone.
  bool latest_poses(std::vector<Pose>& poses, std::uint64_t& version) const;
  std::vector<KeyframeReport> reports() const;
  /// Messages of jobs that failed (an exception on the worker); the back-end goes on with the next job.
  std::vector<std::string> errors() const;

 private:
  void run();
  void process(KeyframeJob& job);
  /// Runs the job's loop_constraints and keeps what it returns (InputError for one that does not end at the
  /// job's keyframe or starts at it, or at the one before while the odometry links them), fusing the feature
  /// points of each constraint's two keyframes; fills the report's loop fields.
  void add_loop_constraints(const KeyframeJob& job, KeyframeReport& report);
  /// T_world_keyframe of every keyframe in the map (worker only).
  std::vector<Pose> keyframe_poses() const;
  void global_ba();
  /// BA with keyframes [first_variable, end) free; fills the report's BA fields.
  void bundle_adjust(int first_variable, KeyframeReport& report);
  void publish(const KeyframeReport& report);

  PinholeCamera camera_;
  SparseBackendConfig config_;
  features::FeatureMap map_;                      // worker only
  std::vector<RelativePoseConstraint> relative_;  // worker only: odometry and loop constraints

  std::atomic<bool> cancel_{false};
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<KeyframeJob> queue_;
  bool busy_ = false, stop_ = false;
  int global_ba_after_ = -1;  ///< run a global BA once this many keyframes are processed (-1: none asked)
  int processed_ = 0;
  int next_keyframe_ = 0;
  std::vector<Pose> published_;
  std::uint64_t version_ = 0;
  std::vector<KeyframeReport> reports_;
  std::vector<std::string> errors_;
  std::thread worker_;  // last: starts after everything it uses
};

}  // namespace fdslam::backend
