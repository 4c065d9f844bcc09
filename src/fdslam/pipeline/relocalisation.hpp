#pragma once
// Relocalisation of a frame against the keyframes of anchored sub-maps: ORB + RANSAC (feature_guess)
// against each keyframe, the best candidates verified densely (the frame tracked against the sub-map's
// ray-cast from the RANSAC pose, with the overlap test of the dense loop constraints). A sub-map started
// after a tracking loss is unanchored (its pose relative to the map is unknown) until a frame in it is
// relocalised this way.
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/map/volume_handle.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/pipeline/feature_guess.hpp"
#include "fdslam/pipeline/verification.hpp"

namespace fdslam::pipeline {

struct RelocalisationConfig {
  bool enabled = true;
  /// An unanchored sub-map tries each of its first every_frames tracked frames, then every every_frames-th.
  int every_frames = 5;
  std::size_t min_inliers = 25;  ///< ORB + RANSAC inliers for a candidate keyframe
  int verify_candidates = 2;     ///< the candidates with most inliers that are verified densely
  /// How far a relocalisation may move the lost segment from where it was guessed to be.
  MotionLimits motion;

  /// Throws InputError naming the field for values that cannot work.
  void validate() const;
};

/// One view in an anchored sub-map that a frame may be relocalised against: its keyframe, or the last
/// frame tracked before the loss.
struct RelocalisationTarget {
  int submap = 0;
  const registration::Keypoints3d* view_orb = nullptr;  ///< ORB of the view
  Pose T_submap_view = Pose::Identity();      ///< the view's pose in the sub-map (keyframe: identity)
  const map::VolumeHandle* volume = nullptr;  ///< pinned only when verified
  /// The sub-map's keyframe pyramid (verify_alignment's second look), built only when needed.
  std::function<odometry::FramePyramid()> keyframe;
};

struct Relocalisation {
  int submap = 0;
  Pose T_submap_camera = Pose::Identity();  ///< the verified pose of the frame in that sub-map
  std::size_t feature_inliers = 0;
  double inlier_fraction = 0.0;  ///< of the dense verification
  AlignmentScores scores;        ///< its second look
};

/// The frame's pose in one of the targets, or nullopt when no candidate passes verify_alignment from its
/// RANSAC pose. `frame`: its pyramid at the verifier's model camera's resolution. Thread-safety: const
/// ray-casts of the volumes only.
std::optional<Relocalisation> relocalise_frame(const registration::Keypoints3d& frame_orb,
                                               const odometry::FramePyramid& frame,
                                               const std::vector<RelocalisationTarget>& targets,
                                               const AlignmentVerifier& verifier,
                                               const FeatureGuessConfig& features,
                                               const RelocalisationConfig& config);

}  // namespace fdslam::pipeline
