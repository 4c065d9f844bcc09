#pragma once
// A coarse pose from ORB features for the dense tracker where the constant-velocity guess is too far off
// (a fast camera): ORB keypoints with depth of the last tracked frame and of the current one, mutual
// nearest matches, and RANSAC absolute orientation (registration::estimate_rigid_ransac). The dense tracker
// then starts from it. The same test relocalises a frame against a keyframe.
#include <cstddef>
#include <optional>

#include "fdslam/core/types.hpp"
#include "fdslam/registration/keypoints.hpp"

namespace fdslam::pipeline {

struct FeatureGuessConfig {
  bool enabled = true;  ///< check and retry frames from the feature pose (below)
  /// Compute the ORB pose for the check. false leaves the check only the wide search
  /// (PipelineConfig::wide_search): an A/B switch for what the features buy.
  bool use_features = true;
  /// A frame is checked against the feature pose when tracking fails, when the predicted motion from the
  /// previous frame (constant velocity) is at least this large (a fast camera: the dense tracker may
  /// converge to a wrong minimum and still pass its checks), or when the tracker corrected the prediction
  /// by at least as much. At 30 fps a hand-held camera rarely moves this much per frame.
  double check_translation = 0.04;  ///< m
  double check_rotation_deg = 5.0;  ///< degrees
  /// A feature pose within this of the dense pose confirms it; otherwise tracking is redone from the
  /// feature pose and the result with the larger inlier fraction is kept.
  double agree_translation = 0.03;  ///< m
  double agree_rotation_deg = 2.0;  ///< degrees
  /// A checked frame whose feature pose cannot be found (too few ORB inliers) keeps its dense pose only
  /// when at least this fraction of its valid pixels matched the model; otherwise it is lost
  /// (LostReason::Unconfirmed). A kidnapped camera can lock onto a wrong wall with 0.1-0.2 of its pixels,
  /// a fast one converge 0.33 m off with 0.36 (docs/records/relocalisation.md: 0.3 against 0.4).
  double unconfirmed_min_fraction = 0.4;
  /// ORB keypoints with depth that both frames need for a missing feature pose to count against the dense
  /// result. With fewer (a textureless scene) the features say nothing, and the dense result is kept
  /// (docs/records/relocalisation.md, "Textureless frames").
  std::size_t informative_keypoints = 100;
  std::size_t min_inliers = 20;    ///< RANSAC inliers for a usable pose
  double inlier_threshold = 0.03;  ///< m, RANSAC inlier distance
  int max_hamming = 64;            ///< of 256 bits: ORB matches farther apart are dropped

  /// Throws InputError naming the field for values that cannot work.
  void validate() const;
};

/// T_reference_current from ORB keypoints (registration::OrbMethod) of two views, or nullopt with fewer than
/// config.min_inliers inliers. `inliers` (optional) receives the inlier count. Deterministic.
std::optional<Pose> feature_guess(const registration::Keypoints3d& reference,
                                  const registration::Keypoints3d& current, const FeatureGuessConfig& config,
                                  std::size_t* inliers = nullptr);

}  // namespace fdslam::pipeline
