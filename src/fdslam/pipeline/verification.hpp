#pragma once
// The one check of a candidate alignment, for loops and relocalisations alike. A view (a keyframe's or a
// frame's pyramid, at the model camera's resolution) is tracked against the target sub-map's ray-cast from
// the candidate pose T_target_guess, with the fixed normal gate. The alignment is the guess corrected by
// the tracker,
//
//   T_target_view = T_target_guess * T_model_view,                                                  (1)
//
// and it must pass, in this order:
//  a. the tracker converged and passed its own checks, and at least min_inlier_fraction of the view's
//     valid pixels matched the target's image at the guess (TrackingResult::inlier_fraction);
//  b. the second look, at the corrected pose (AlignmentScores), each way where both sides have a volume:
//     - surface agreement: the target re-rendered at T_target_view; of the view's pixels where both have a
//       surface, those within agree_distance point-to-plane and the tracker's normal gate,
//         agreement = #{|n_r . (p_v - p_r)| < agree_distance, n_v . n_r >= cos(gate)} / #{both valid};  (2)
//     - free space: a view point q = T_target_view p_v that the target's keyframe camera sees in front of
//       what it measured there (the nearest depth z of the 3x3 pixels around q's projection) by more than
//       margin(z) = free_space_margin + free_space_margin_per_m2 z^2 is surface where the target's camera
//       saw through the air,
//         free_space_violation = #{q_z < z - margin(z)} / #{q seen by the keyframe};                  (3)
//       and, over the whole sub-map, a view point that lies in target voxels observed free (normalised
//       TSDF saturated: more than the truncation in front of an observed surface) still after moving it
//       margin(z_v) further along its own ray (z_v: its depth in the view), the view's depth noise, as (3)
//       allows the keyframe's,
//         volume_violation = #{free(q) and free(q + margin(z_v) d_v)} / #{q in observed voxels};     (4)
//       view pixels at a depth edge (a 4-neighbour missing or margin(z_v) away in depth: the sensor's
//       mixed pixels) count in neither. A candidate the target's keyframe does not see (3 unmeasured,
//       fewer than 200 points) fails: without that view there is no free space to contradict it;
//     - conditioning: the worst-direction sigmas of the final alignment, 1/sqrt(lambda_min) of the
//       Schur complements of TrackingResult::information (translation and rotation blocks; residuals of
//       one Huber scale), so that a wall sliding along a wall is degenerate, not confirmed.
//     A wrong local minimum can match the image at the guess (a); it cannot put surface where the other
//     side saw free space without (3) or (4) showing it, which needs no texture.
#include <functional>
#include <string>
#include <utility>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/surface_image.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/map/volume_handle.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/odometry/tracker.hpp"
#include "fdslam/pipeline/submap.hpp"

namespace fdslam::pipeline {

/// How far the camera can move while it is lost (tracking failed): from where it was guessed to be, at most
/// jump_translation + max_speed * t and jump_rotation_deg + max_turn_rate_deg * t after t seconds lost. The
/// fastest motion in the data with ground truth is 0.9 m/s and 156 deg/s (docs/records/loop_verification.md).
/// A place that looks the same elsewhere (another identical room) is then refused unless the camera could
/// have got there. Read by relocalisations and by loops across a loss.
struct MotionLimits {
  double max_speed = 2.0;            ///< m/s
  double max_turn_rate_deg = 360.0;  ///< degrees/s
  double jump_translation = 0.2;     ///< m
  double jump_rotation_deg = 15.0;   ///< degrees
  /// How far the camera can have moved after `seconds` unobserved: translation (m), rotation (degrees).
  std::pair<double, double> reach(double seconds) const {
    return {jump_translation + max_speed * seconds, jump_rotation_deg + max_turn_rate_deg * seconds};
  }
  /// Throws InputError naming `what` for a negative or non-finite limit.
  void validate(const std::string& what) const;
};

/// The thresholds of every verification, loops and relocalisations alike (pipeline.verification).
struct VerificationConfig {
  /// Of the view's valid pixels matching the target's ray-cast (tracking itself asks for 0.1;
  /// measurements: docs/records/defaults.md).
  double min_inlier_fraction = 0.3;
  /// Two alignments of one pair agree within this (m, degrees). A learned candidate whose keyframe sees
  /// little of the closed sub-map from its side is verified the other way too (the candidate's keyframe
  /// against the closed sub-map's ray-cast), and that result counts when it agrees with the first: at the
  /// end of a loop the closed sub-map's keyframe (its first frame) is still short of the start, whose
  /// keyframe sees what the sub-map holds.
  double agree_translation = 0.03;
  double agree_rotation_deg = 2.0;
  /// The second look (the header's b; measurements: docs/records/loop_verification.md).
  double agree_distance = 0.02;          ///< m, point-to-plane distance of a pixel that agrees, Eq. (2)
  double min_agreement = 0.0;            ///< Eq. (2), each way (0: measured, not a gate)
  double free_space_margin = 0.05;       ///< m, Eq. (3), plus the depth noise term below
  /// m per m^2: the margin grows with the measured depth z as free_space_margin + this * z^2, 3 sigmas of
  /// a structured-light sensor's depth noise (Khoshelham and Elberink 2012: sigma_z = 1.43e-3 z^2).
  double free_space_margin_per_m2 = 0.0043;
  /// margin(z) = free_space_margin + free_space_margin_per_m2 z^2 (m) at depth z (m), in z's precision.
  template <class T>
  T free_space_margin_at(T z) const {
    return static_cast<T>(free_space_margin) + static_cast<T>(free_space_margin_per_m2) * z * z;
  }
  double max_free_space_violation = 0.05;  ///< Eq. (3), each way
  double max_volume_violation = 0.05;      ///< Eq. (4), each way
  double max_sigma_translation = 0.02;     ///< m, worst direction of the final alignment
  double max_sigma_rotation_deg = 1.0;     ///< degrees
  /// Off: only (a) decides (the second look is still measured and recorded).
  bool second_look = true;
  /// A match with no odometry to check it against (a relocalisation, a loop across a loss) must show
  /// free-space evidence measured, and violations under this fraction of the limits above
  /// (AlignmentVerifier::unlinked_failure).
  double unlinked_factor = 0.5;

  /// Throws InputError naming the field for a fraction outside (0, 1] or a non-positive agreement.
  void validate() const;
};

/// The second look at a converged alignment (the header's b). Fractions in [0, 1]; -1: not measured (no
/// pixel to count, or that side of the candidate was not given). Each fraction is the worse of the two ways.
struct AlignmentScores {
  double overlap = -1.0;               ///< of the view's valid pixels, those where the re-rendered target has surface
  double agreement = -1.0;             ///< Eq. (2)
  double free_space_violation = -1.0;  ///< Eq. (3)
  double volume_violation = -1.0;      ///< Eq. (4)
  double sigma_translation = -1.0;     ///< m
  double sigma_rotation_deg = -1.0;    ///< degrees
  int directions = 0;                  ///< ways measured: 1, or 2 when both sides have a volume and keyframe
  /// The first test (a..b) the scores fail, or empty when they pass every one.
  std::string failed;
};

/// The other side of a candidate, for the second look (each may be null: that part is not measured).
struct CounterEvidence {
  /// The target sub-map's keyframe pyramid (its camera is the sub-map frame), at the model resolution;
  /// called only when the first test (a) passed.
  std::function<odometry::FramePyramid()> target_keyframe;
  /// The view's own sub-map, in the view's camera frame (a sub-map's keyframe view), for the other way.
  const map::VolumeHandle* view_volume = nullptr;
};

/// What verify_alignment measured of one candidate.
struct AlignmentCheck {
  bool tracked = false;  ///< the tracker converged and passed its own checks
  odometry::LostReason reason = odometry::LostReason::None;  ///< why not, when not tracked
  double inlier_fraction = 0.0;  ///< of the view's valid pixels matching the target's ray-cast
  /// Eq. (1); computed also when the check fails (the tracker's last iterate then, do not use it).
  Pose T_target_view = Pose::Identity();
  AlignmentScores scores;  ///< measured when (a) passed
  double ms = 0.0;         ///< time the check took (the ray-casts, tracking and second look)
  /// Passed (a) and, with VerificationConfig::second_look, the second look (scores.failed empty).
  bool accepted = false;
  /// Why not accepted ("not tracked (reason)", "small overlap", or the second look's failed test).
  std::string why_not() const;
};

/// The tracker that checks loops and relocalisations, with the model camera it ray-casts at. Immutable
/// after construction: one verifier may serve several threads at once (each passes its own scratch image).
class AlignmentVerifier {
 public:
  /// `tracker`: the front-end's settings; the verifier's gate on normals is never widened, since a gate
  /// widened to what matches would also let a wrong alignment pass. `model_camera`: the ray-casts' camera.
  /// Throws InputError for a bad `config`.
  AlignmentVerifier(const odometry::TrackerConfig& tracker, const PinholeCamera& model_camera,
                    const VerificationConfig& config = {});

  /// Checks the view against `target` (pinned for the ray-cast; a closed sub-map's volume: const reads
  /// only) from T_target_guess (m, the view's camera in the target sub-map's frame). `scratch` is the
  /// ray-cast's buffer, reused across calls. `other`: what the second look compares against besides the
  /// target's volume.
  AlignmentCheck verify_alignment(const map::VolumeHandle& target, const Pose& T_target_guess,
                                  const odometry::FramePyramid& view, SurfaceImage& scratch,
                                  const CounterEvidence& other = {}) const;
  /// The second look at T_target_view (the header's b), without the gates' verdict in `accepted`.
  AlignmentScores second_look(const map::VolumeHandle& target, const Pose& T_target_view,
                              const odometry::FramePyramid& view, const Eigen::Matrix<double, 6, 6>& information,
                              SurfaceImage& scratch, const CounterEvidence& other = {}) const;
  /// Why scores that passed the second look are still not enough for a match that no odometry checks
  /// (VerificationConfig::unlinked_factor), or empty when they are.
  std::string unlinked_failure(const AlignmentScores& scores) const;
  /// Two alignments of one pair agree: T_a_b_1 * T_b_a_2 is within the agreement thresholds.
  bool agree(const Pose& T_a_b_1, const Pose& T_b_a_2) const;

  /// A keyframe's pyramid at the model camera's resolution, the view verify_alignment checks (`camera`:
  /// the keyframe images' camera). Decodes the images when they are compact or on disk.
  odometry::FramePyramid keyframe_pyramid(const Keyframe& keyframe, const PinholeCamera& camera) const;

  const odometry::Tracker& tracker() const { return tracker_; }
  const PinholeCamera& model_camera() const { return model_camera_; }
  const VerificationConfig& config() const { return config_; }

 private:
  odometry::Tracker tracker_;
  PinholeCamera model_camera_;
  VerificationConfig config_;
};

}  // namespace fdslam::pipeline
