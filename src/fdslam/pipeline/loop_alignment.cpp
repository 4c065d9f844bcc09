#include "fdslam/pipeline/loop_alignment.hpp"

#include <cassert>
#include <cmath>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"

namespace fdslam::pipeline {

void LoopAlignmentConfig::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(max_distance)) throw InputError("loops.max_distance must be positive");
  if (!positive(max_angle_deg) || max_angle_deg > 180.0)
    throw InputError("loops.max_angle_deg must be in (0, 180]");
  if (!positive(sigma_translation) || !positive(sigma_rotation))
    throw InputError("loops.sigma_translation and loops.sigma_rotation must be positive");
}

std::vector<backend::RelativePoseConstraint> align_to_older_submaps(int k, bool started_lost,
                                                                    const odometry::FramePyramid& keyframe,
                                                                    const VolumeHandles& volumes,
                                                                    const std::vector<Pose>& T_world_keyframe,
                                                                    const AlignmentVerifier& verifier,
                                                                    const LoopAlignmentConfig& config) {
  assert(static_cast<int>(volumes.size()) > k - 1 && static_cast<int>(T_world_keyframe.size()) > k);
  std::vector<backend::RelativePoseConstraint> out;
  if (!config.enabled) return out;
  SurfaceImage model;
  const int end = started_lost ? k : k - 1;
  for (int j = 0; j < end; ++j) {
    const Pose T_j_guess = T_world_keyframe[j].inverse() * T_world_keyframe[k];
    if (!within(T_j_guess, config.max_distance, config.max_angle_deg)) continue;
    const AlignmentCheck check = verifier.verify_alignment(*volumes[j], T_j_guess, keyframe, model);
    if (!check.accepted) continue;
    out.push_back({j, k, check.T_target_view, config.sigma_translation, config.sigma_rotation});
  }
  return out;
}

}  // namespace fdslam::pipeline
