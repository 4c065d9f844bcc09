#include "fdslam/pipeline/loop_alignment.hpp"

#include <cassert>

#include <fmt/format.h>

#include "fdslam/core/se3.hpp"
#include "fdslam/pipeline/pipeline_fields.hpp"

namespace fdslam::pipeline {

void LoopAlignmentConfig::validate() const {
  validate_fields("loops", *this, [](auto& io, LoopAlignmentConfig& c) { visit_all(io, c); });
}

std::pair<double, double> Chain::drift(int a, int b) const {
  assert(0 <= a && a < b && static_cast<int>(T_world_keyframe.size()) > b && static_cast<int>(lost_s.size()) > b);
  double t = odometry.translation, r = odometry.rotation_deg;
  for (int i = a + 1; i <= b; ++i) {
    const double lost = lost_s[std::size_t(i)];
    if (lost > 0.0) {  // a guess: as far as the camera could have moved unseen (infinite when unknown)
      const auto [reach_t, reach_r] = motion.reach(lost);
      t += reach_t;
      r += reach_r;
      continue;
    }
    const double length = (T_world_keyframe[i - 1].inverse() * T_world_keyframe[i]).translation().norm();
    t += odometry.translation_per_metre * length;
    r += odometry.rotation_deg_per_metre * length;
  }
  return {t, r};
}

bool Chain::linked(int a, int b) const {
  for (int i = a + 1; i <= b; ++i)
    if (lost_s[std::size_t(i)] > 0.0) return false;
  return true;
}

namespace {

/// Why two world poses of one sub-map, reached through sub-maps a and b (a < b), are further apart than
/// the drift of the chain a..b allows (`what` says which two), or empty.
std::string beyond_drift(const Pose& T_world_via_a, const Pose& T_world_via_b, int a, int b, const Chain& chain,
                         const char* what) {
  const auto [max_t, max_r] = chain.drift(a, b);
  const PoseError e = pose_error(T_world_via_a, T_world_via_b);
  if (e.translation <= max_t && e.rotation_deg <= max_r) return {};
  return fmt::format("{} ({:.3f} m / {:.1f} deg; allowed {:.3f} m / {:.1f} deg)", what, e.translation,
                     e.rotation_deg, max_t, max_r);
}

}  // namespace

std::string odometry_disagreement(int j, int k, const Pose& T_j_k, const Chain& chain) {
  return beyond_drift(chain.T_world_keyframe[j] * T_j_k, chain.T_world_keyframe[k], j, k, chain,
                      "disagrees with the odometry");
}

std::string loops_disagree(int a, const Pose& T_a_k, int b, const Pose& T_b_k, const Chain& chain) {
  if (a == b) return {};
  if (a > b) return loops_disagree(b, T_b_k, a, T_a_k, chain);
  return beyond_drift(chain.T_world_keyframe[a] * T_a_k, chain.T_world_keyframe[b] * T_b_k, a, b, chain,
                      "contradicts another loop of the sub-map");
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
    c.take(check);
    c.reason = check.accepted ? "near the pose guess" : check.why_not();
    out.push_back(c);
  }
  return out;
}

}  // namespace fdslam::pipeline
