#pragma once
// Dense loop constraints between sub-maps: a closed sub-map's keyframe is aligned, with the frame-to-model
// tracker, to the ray-cast of each older sub-map whose keyframe lies near it (at the back-end's current
// poses). Each alignment that passes the tracker's own checks and an overlap test becomes a relative pose
// constraint T_older_keyframe for bundle adjustment, next to the consecutive sub-maps' odometry. Sub-maps
// are ~1 m apart, so after a loop the camera tracks in a new sub-map that overlaps an old one; without
// these constraints only the feature matches tie the two.
#include <vector>

#include "fdslam/backend/bundle_adjustment.hpp"
#include "fdslam/core/camera.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/pipeline/submap.hpp"
#include "fdslam/pipeline/verification.hpp"

namespace fdslam::pipeline {

struct LoopAlignmentConfig {
  bool enabled = true;
  /// Older keyframes within this distance (m) and angle (deg) of the new one are candidates; the overlap
  /// test below decides. The guess comes from the back-end's poses, and the tracker corrects up to
  /// 0.3 m / 30 deg of it (its divergence limits; measurements: docs/records/defaults.md).
  double max_distance = 1.5;
  double max_angle_deg = 90.0;
  /// Sigmas of the constraint (m, rad per axis): a frame-to-model alignment like the odometry's.
  double sigma_translation = 0.005;
  double sigma_rotation = 0.002;

  /// Throws InputError naming the field for a non-positive distance or sigma, an angle outside (0, 180].
  void validate() const;
};

/// Aligns keyframe `k` (its pyramid at the verifier's model camera's resolution) to the volumes of sub-maps
/// 0..k-2 (volumes[j], in sub-map j's frame) near it at T_world_keyframe (sizes >= k + 1); returns the
/// constraints {from = j, to = k, T_j_k}. Sub-map k-1 is skipped (the odometry links it) unless the
/// keyframe `started_lost`: then its link to k-1 is a guess, and aligning to k-1 relocalises it.
/// Each alignment is checked by verify_alignment from the guess. Thread-safety: reads the volumes through
/// const ray-casts only.
std::vector<backend::RelativePoseConstraint> align_to_older_submaps(int k, bool started_lost,
                                                                    const odometry::FramePyramid& keyframe,
                                                                    const VolumeHandles& volumes,
                                                                    const std::vector<Pose>& T_world_keyframe,
                                                                    const AlignmentVerifier& verifier,
                                                                    const LoopAlignmentConfig& config);

}  // namespace fdslam::pipeline
