#pragma once
// Loop detection with the learned descriptors (place/descriptor_model.hpp): when a sub-map closes, its
// coloured zero-level cloud is described (M keypoints with local descriptors, one global descriptor); its k
// nearest older sub-maps in global-descriptor space, among all of them (not only those near the pose
// guess), are candidates; each is aligned by RANSAC absolute orientation on mutual local-descriptor
// matches and verified densely (the keyframe tracked against the candidate's ray-cast from the RANSAC
// pose, with the overlap test of the dense loop constraints). Every candidate is logged with why it was
// accepted or not.
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fdslam/backend/bundle_adjustment.hpp"
#include "fdslam/core/camera.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/odometry/tracker.hpp"
#include "fdslam/place/descriptor_model.hpp"
#include "fdslam/place/global_index.hpp"
#include "fdslam/place/keypoints.hpp"
#include "fdslam/place/point_cloud.hpp"

namespace fdslam::pipeline {

struct PlaceRecognitionConfig {
  bool enabled = true;
  std::string model;               ///< descriptor model file; empty: the shipped one
  place::CloudConfig cloud;        ///< the sub-map cloud (budget N)
  int candidates = 3;              ///< k nearest older sub-maps in global-descriptor space
  int skip_recent = 1;             ///< sub-maps k-1 .. k-skip_recent are no candidates (odometry links them)
  std::size_t min_inliers = 12;    ///< RANSAC inliers among the mutual local-descriptor matches
  double inlier_threshold = 0.05;  ///< m, RANSAC
  double min_inlier_fraction = 0.3;  ///< dense verification: keyframe pixels matching the candidate
  /// A candidate whose keyframe sees little of the closed sub-map from its side is verified the other way
  /// too: the candidate's keyframe tracked against the closed sub-map's ray-cast. That result counts when
  /// it agrees with the first within this (m, degrees). At the end of a loop the closed sub-map's keyframe
  /// (its first frame) is still short of the start, whose keyframe sees what the sub-map holds.
  double reverse_agree_translation = 0.03;
  double reverse_agree_rotation_deg = 2.0;

  /// Throws InputError naming the field for values that cannot work.
  void validate() const;
};

/// One candidate of one closed sub-map, as stats.json `loops` reports it.
struct LoopCandidate {
  int submap = 0;           ///< the closed sub-map (the query)
  int candidate = 0;        ///< the older sub-map
  int rank = 0;             ///< 0: nearest in global-descriptor space; -1: found near the pose guess
  float distance = 0.0f;    ///< between the global descriptors
  std::size_t matches = 0;  ///< mutual local-descriptor matches
  std::size_t inliers = 0;  ///< RANSAC inliers among them
  bool tracked = false;     ///< dense verification converged and passed the tracker's checks
  double inlier_fraction = 0.0;
  /// The candidate's keyframe against the closed sub-map (tried when inlier_fraction is too small; -1: not
  /// tried, or it did not track or disagreed).
  double reverse_inlier_fraction = -1.0;
  bool accepted = false;
  std::string reason;  ///< why not accepted ("few inliers", "not tracked", "small overlap", "linked")
  Pose T_candidate_submap = Pose::Identity();
};

/// Per sub-map times of the learned path (ms, on the back-end's thread).
struct PlaceTiming {
  int submap = 0;
  double describe_ms = 0.0, retrieval_ms = 0.0, alignment_ms = 0.0;
};

/// Every loop candidate of a run, learned or dense (rank -1: found near the pose guess by
/// align_to_older_submaps). Thread-safe.
class LoopLog {
 public:
  void add(const std::vector<LoopCandidate>& candidates);
  /// Logs the constraints that the dense alignment near the pose guess found for sub-map k.
  void add_dense(int k, const std::vector<backend::RelativePoseConstraint>& constraints);
  std::vector<LoopCandidate> entries() const;

 private:
  mutable std::mutex mutex_;
  std::vector<LoopCandidate> entries_;
};

/// The sub-maps' descriptors. add_submap() runs on the back-end's worker only (one call at a time);
/// timings() may be called from any thread.
class PlaceDatabase {
 public:
  /// Loads the model (InputError naming the file when it cannot be read).
  explicit PlaceDatabase(const PlaceRecognitionConfig& config);

  /// Describes closed sub-map k (volumes[k], in its keyframe frame), finds and verifies its loop candidates
  /// among the sub-maps described before, then stores it. `keyframe` is k's keyframe pyramid and
  /// `older_keyframe(j)` returns sub-map j's (empty: no reverse verification). Candidates in `linked`
  /// (already constrained to k) are logged but not aligned again. Every candidate goes to `log`. Returns
  /// the accepted constraints {candidate, k, T_candidate_k}.
  std::vector<backend::RelativePoseConstraint> add_submap(
      int k, const std::vector<const map::TsdfVolume*>& volumes, const odometry::FramePyramid& keyframe,
      const std::function<odometry::FramePyramid(int)>& older_keyframe, const std::vector<int>& linked,
      const odometry::Tracker& tracker, const PinholeCamera& model_camera, double sigma_translation,
      double sigma_rotation, LoopLog& log);

  std::vector<PlaceTiming> timings() const;

 private:
  PlaceRecognitionConfig config_;
  place::DescriptorModel model_;
  place::GlobalIndex index_;
  std::vector<place::Keypoints3d> keypoints_;  ///< local descriptors by sub-map id (none for one too small)
  mutable std::mutex mutex_;                   // guards timings_
  std::vector<PlaceTiming> timings_;
};

}  // namespace fdslam::pipeline
