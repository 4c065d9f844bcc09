#pragma once
// The one check of a candidate alignment, for loops and relocalisations alike: a view (a keyframe's or a
// frame's pyramid, at the model camera's resolution) is tracked against the target sub-map's ray-cast from
// the candidate pose T_target_guess, with the fixed normal gate. The alignment is the guess corrected by
// the tracker,
//
//   T_target_view = T_target_guess * T_model_view,                                                  (1)
//
// and it passes when the tracker converged and passed its own checks and at least
// VerificationConfig::min_inlier_fraction of the view's valid pixels match the target
// (TrackingResult::inlier_fraction).
#include "fdslam/core/camera.hpp"
#include "fdslam/core/surface_image.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/map/volume_handle.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/odometry/tracker.hpp"
#include "fdslam/pipeline/submap.hpp"

namespace fdslam::pipeline {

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

  /// Throws InputError naming the field for a fraction outside (0, 1] or a non-positive agreement.
  void validate() const;
};

/// What verify_alignment measured of one candidate.
struct AlignmentCheck {
  bool tracked = false;  ///< the tracker converged and passed its own checks
  odometry::LostReason reason = odometry::LostReason::None;  ///< why not, when not tracked
  double inlier_fraction = 0.0;  ///< of the view's valid pixels matching the target's ray-cast
  /// Eq. (1); computed also when the check fails (the tracker's last iterate then, do not use it).
  Pose T_target_view = Pose::Identity();
  bool accepted = false;  ///< tracked and inlier_fraction >= VerificationConfig::min_inlier_fraction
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
  /// ray-cast's buffer, reused across calls.
  AlignmentCheck verify_alignment(const map::VolumeHandle& target, const Pose& T_target_guess,
                                  const odometry::FramePyramid& view, SurfaceImage& scratch) const;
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
