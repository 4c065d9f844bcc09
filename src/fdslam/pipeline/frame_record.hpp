#pragma once
// What the system knows about each processed frame.
#include <cstddef>

#include "fdslam/core/types.hpp"
#include "fdslam/odometry/tracker.hpp"

namespace fdslam::pipeline {

/// Milliseconds spent on each stage of one frame.
struct FrameTiming {
  double pyramid = 0.0, tracking = 0.0, integration = 0.0, raycast = 0.0, total = 0.0;
};

/// What the system knows about one processed frame.
struct FrameRecord {
  std::size_t index = 0;
  double timestamp = 0.0;
  int submap = 0;  ///< id of the sub-map the frame belongs to; -1 before the first frame with depth
  Pose T_submap_camera = Pose::Identity();
  bool lost = false;  ///< tracking failed on this frame (its pose is a constant-velocity guess)
  odometry::LostReason lost_reason = odometry::LostReason::None;
  std::size_t inliers = 0;           ///< of the kept tracking result (TrackingResult)
  double inlier_fraction = 0.0;      ///< of the kept tracking result
  double overlap_agreement = 0.0;    ///< of the kept tracking result
  bool widened_normal_gate = false;  ///< of the kept tracking result (TrackingResult)
  double photometric_gain = 1.0;     ///< of the kept tracking result (TrackerConfig::photometric_affine)
  int iterations = 0;                ///< Gauss-Newton iterations of the kept tracking result, all levels
  bool feature_checked = false;      ///< compared with an ORB + RANSAC pose (see FeatureGuessConfig)
  bool feature_guess = false;  ///< tracked on a retry from the ORB + RANSAC pose (the motion guess failed)
  bool wide_search = false;    ///< tracked after the wider coarse search (WideSearchConfig)
  /// Ray-casts of the model after this frame's integration: 0 (the one before serves the next frame too,
  /// ModelRefreshConfig), 1, or 2 in a hand-over (the previous sub-map's, then the active one's where the
  /// previous one did not cover the frame).
  int model_raycasts = 0;
  FrameTiming timing;
};

/// The kept tracking result's figures in the frame's record.
void keep_figures(const odometry::TrackingResult& result, FrameRecord& record);

}  // namespace fdslam::pipeline
