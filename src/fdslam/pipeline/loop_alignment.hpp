#pragma once
// Dense loop constraints between sub-maps: a closed sub-map's keyframe is aligned, with the frame-to-model
// tracker, to the ray-cast of each older sub-map whose keyframe lies near it (at the back-end's current
// poses). Each alignment that passes the tracker's own checks and an overlap test becomes a relative pose
// constraint T_older_keyframe for bundle adjustment, next to the consecutive sub-maps' odometry. Sub-maps
// are ~1 m apart, so after a loop the camera tracks in a new sub-map that overlaps an old one; without
// these constraints only the feature matches tie the two.
#include <functional>
#include <string>
#include <vector>

#include "fdslam/backend/bundle_adjustment.hpp"
#include "fdslam/core/camera.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/pipeline/loop_candidate.hpp"
#include "fdslam/pipeline/submap.hpp"
#include "fdslam/pipeline/verification.hpp"

namespace fdslam::pipeline {

/// Fault injection, for tests and the hard-case benchmark (scripts/hard_cases.sh): wrong loop candidates
/// on purpose, each logged (rank -2, "injected") and counted against the ground truth like any other.
struct LoopInjection {
  int every = 0;                   ///< 0: off; else closed sub-maps k >= 2 with k % every == 0 get one
  double translation = 0.5;        ///< m: the candidate is the back-end's current T_j_k (j = k - 2) moved
  double rotation_deg = 15.0;      ///< by this and turned by this
  bool skip_verification = false;  ///< straight into the back-end as an accepted loop
};

/// How far a loop may disagree with the odometry chain between its two sub-maps: the drift the odometry
/// can have over that path, translation <= translation + translation_per_metre * L and rotation <=
/// rotation_deg + rotation_deg_per_metre * L, L the chain's path length (m) at the back-end's poses. On the
/// sequences with ground truth the keyframes' relative error stays under 0.08 m and 5.6 deg for paths up to
/// 8 m (docs/records/loop_verification.md); 5 % of the path is 2.5x the worst rate measured beyond 2 m.
/// A link broken by a loss (a sub-map started lost and not relocalised) is bounded instead by how far the
/// camera can have moved while lost (MotionLimits; Chain::drift).
struct OdometryBound {
  double translation = 0.1;             ///< m
  double translation_per_metre = 0.05;  ///< m/m
  double rotation_deg = 8.0;            ///< degrees
  double rotation_deg_per_metre = 1.0;  ///< degrees/m
};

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
  /// Cauchy scale of a loop in bundle adjustment, in sigmas (backend::RelativePoseConstraint::robust_scale;
  /// 0: plain least squares). A wrong loop fed straight to the back-end bends RedKitchen by 0.13-0.26 m in
  /// plain least squares, by 0.001 m with 10; the clean runs pay up to 12 % of ATE for it (kidnap), 3 sigmas
  /// more (docs/records/loop_verification.md).
  double robust_scale = 10.0;
  OdometryBound odometry;  ///< loops.odometry_bound
  LoopInjection inject;    ///< pipeline.experimental.inject_loops

  /// Throws InputError naming the field for a non-positive distance or sigma, an angle outside (0, 180].
  void validate() const;
};

/// What the dense search of keyframe k sees: its pyramid at the verifier's model camera's resolution, the
/// sub-maps' volumes (volumes[j] in sub-map j's frame, the query's included) and their keyframes' pyramids.
struct DenseLoopViews {
  const odometry::FramePyramid& keyframe;
  const VolumeHandles& volumes;
  std::function<odometry::FramePyramid(int)> keyframe_of;  ///< sub-map j's keyframe pyramid
};

/// The chain of sub-maps 0..k for the consistency tests: lost_s[i] is 0 where sub-map i is linked to i-1 by
/// odometry, else the seconds the camera was lost before it started (its link is a guess; infinity: not
/// known). T_world_keyframe: the back-end's poses.
struct Chain {
  const std::vector<Pose>& T_world_keyframe;
  const std::vector<double>& lost_s;
  const OdometryBound& odometry;
  const MotionLimits& motion;
  /// The drift the chain a..b (a < b) can have: translation (m) and rotation (deg); infinite when a link's
  /// lost time is unknown. Each odometry link adds its share of OdometryBound, each guessed one what the
  /// camera could have moved while lost (MotionLimits).
  std::pair<double, double> drift(int a, int b) const;
  /// True when every link of a..b is odometry.
  bool linked(int a, int b) const;
};

/// Why the loop T_j_k (j < k) disagrees with the chain j..k (Chain::drift), or empty when it agrees.
std::string odometry_disagreement(int j, int k, const Pose& T_j_k, const Chain& chain);

/// Why the loop T_a_k (from sub-map a) contradicts the loop T_b_k (from sub-map b) of the same sub-map k,
/// or empty: the two put k at world poses T_world_a T_a_k and T_world_b T_b_k that must agree within the
/// drift of the chain between a and b.
std::string loops_disagree(int a, const Pose& T_a_k, int b, const Pose& T_b_k, const Chain& chain);

/// Aligns keyframe `k` to the volumes of sub-maps 0..k-2 near it at T_world_keyframe (sizes >= k + 1) and
/// returns every candidate tried (rank -1, "near the pose guess"); an accepted one's T_candidate_submap is
/// T_j_k. Sub-map k-1 is skipped (the odometry links it) unless the keyframe `started_lost`: then its link
/// to k-1 is a guess, and aligning to k-1 relocalises it. Each alignment is checked by verify_alignment
/// from the guess, with both keyframes and volumes for the second look. Thread-safety: reads the volumes
/// through const ray-casts only.
std::vector<LoopCandidate> align_to_older_submaps(int k, bool started_lost, const DenseLoopViews& views,
                                                  const std::vector<Pose>& T_world_keyframe,
                                                  const AlignmentVerifier& verifier,
                                                  const LoopAlignmentConfig& config);

}  // namespace fdslam::pipeline
