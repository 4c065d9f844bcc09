#include "fdslam/pipeline/loop_alignment.hpp"

#include <cassert>
#include <cmath>

#include <fmt/format.h>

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
  if (!(robust_scale >= 0.0) || !std::isfinite(robust_scale))
    throw InputError("loops.robust_scale must be >= 0 (0: no robust loss)");
  const OdometryBound& b = odometry;
  for (const double v : {b.translation, b.translation_per_metre, b.rotation_deg, b.rotation_deg_per_metre})
    if (!(v >= 0.0) || !std::isfinite(v)) throw InputError("loops.odometry_bound: every bound must be >= 0");
  if (inject.every < 0 || !(inject.translation >= 0.0) || !(inject.rotation_deg >= 0.0))
    throw InputError("experimental.inject_loops: every, translation and rotation_deg must be >= 0");
}

std::string odometry_disagreement(int j, int k, const Pose& T_j_k, const std::vector<Pose>& T_world_keyframe,
                                  const std::vector<bool>& started_lost, const OdometryBound& bound) {
  assert(0 <= j && j < k && static_cast<int>(T_world_keyframe.size()) > k &&
         static_cast<int>(started_lost.size()) > k);
  double length = 0.0;
  for (int i = j + 1; i <= k; ++i) {
    if (started_lost[std::size_t(i)]) return {};
    length += (T_world_keyframe[i - 1].inverse() * T_world_keyframe[i]).translation().norm();
  }
  const PoseError e = pose_error(T_world_keyframe[j].inverse() * T_world_keyframe[k], T_j_k);
  const double max_t = bound.translation + bound.translation_per_metre * length;
  const double max_r = bound.rotation_deg + bound.rotation_deg_per_metre * length;
  if (e.translation <= max_t && e.rotation_deg <= max_r) return {};
  return fmt::format("disagrees with the odometry ({:.3f} m / {:.1f} deg over {:.2f} m; allowed {:.3f} m / {:.1f} deg)",
                     e.translation, e.rotation_deg, length, max_t, max_r);
}

std::vector<LoopCandidate> align_to_older_submaps(int k, bool started_lost, const DenseLoopViews& views,
                                                  const std::vector<Pose>& T_world_keyframe,
                                                  const AlignmentVerifier& verifier,
                                                  const LoopAlignmentConfig& config) {
  assert(static_cast<int>(views.volumes.size()) > k && static_cast<int>(T_world_keyframe.size()) > k);
  std::vector<LoopCandidate> out;
  if (!config.enabled) return out;
  SurfaceImage model;
  const int end = started_lost ? k : k - 1;
  for (int j = 0; j < end; ++j) {
    const Pose T_j_guess = T_world_keyframe[j].inverse() * T_world_keyframe[k];
    if (!within(T_j_guess, config.max_distance, config.max_angle_deg)) continue;
    const CounterEvidence other{[&] { return views.keyframe_of(j); }, views.volumes[std::size_t(k)].get()};
    const AlignmentCheck check =
        verifier.verify_alignment(*views.volumes[std::size_t(j)], T_j_guess, views.keyframe, model, other);
    LoopCandidate c;
    c.submap = k;
    c.candidate = j;
    c.rank = -1;
    c.tracked = check.tracked;
    c.inlier_fraction = check.inlier_fraction;
    c.scores = check.scores;
    c.verify_ms = check.ms;
    c.accepted = check.accepted;
    c.reason = check.accepted ? "near the pose guess" : check.why_not();
    c.T_candidate_submap = check.T_target_view;
    out.push_back(c);
  }
  return out;
}

}  // namespace fdslam::pipeline
