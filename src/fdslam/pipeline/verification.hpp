#pragma once
// The one check of a candidate alignment, for loops and relocalisations alike: a view (a keyframe's or a
// frame's pyramid, at the model camera's resolution) is tracked against the target sub-map's ray-cast from
// the candidate pose T_target_guess, with the fixed normal gate. The alignment is the guess corrected by
// the tracker,
//
//   T_target_view = T_target_guess * T_model_view,                                                  (1)
//
// and it passes when the tracker converged and passed its own checks and at least min_inlier_fraction of
// the view's valid pixels match the target (TrackingResult::inlier_fraction).
#include "fdslam/core/camera.hpp"
#include "fdslam/core/surface_image.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/map/volume_handle.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/odometry/tracker.hpp"
#include "fdslam/pipeline/submap.hpp"

namespace fdslam::pipeline {

/// What verify_alignment measured of one candidate.
struct AlignmentCheck {
  bool tracked = false;  ///< the tracker converged and passed its own checks
  odometry::LostReason reason = odometry::LostReason::None;  ///< why not, when not tracked
  double inlier_fraction = 0.0;  ///< of the view's valid pixels matching the target's ray-cast
  /// Eq. (1); computed also when the check fails (the tracker's last iterate then, do not use it).
  Pose T_target_view = Pose::Identity();
  bool accepted = false;  ///< tracked and inlier_fraction >= the asked minimum
};

/// The tracker that checks loops and relocalisations, with the model camera it ray-casts at. Immutable
/// after construction: one verifier may serve several threads at once (each passes its own scratch image).
class AlignmentVerifier {
 public:
  /// `tracker`: the front-end's settings; the verifier's gate on normals is never widened, since a gate
  /// widened to what matches would also let a wrong alignment pass. `model_camera`: the ray-casts' camera.
  AlignmentVerifier(const odometry::TrackerConfig& tracker, const PinholeCamera& model_camera);

  /// Checks the view against `target` (pinned for the ray-cast; a closed sub-map's volume: const reads
  /// only) from T_target_guess (m, the view's camera in the target sub-map's frame). `scratch` is the
  /// ray-cast's buffer, reused across calls.
  AlignmentCheck verify_alignment(const map::VolumeHandle& target, const Pose& T_target_guess,
                                  const odometry::FramePyramid& view, double min_inlier_fraction,
                                  SurfaceImage& scratch) const;

  /// A keyframe's pyramid at the model camera's resolution, the view verify_alignment checks (`camera`:
  /// the keyframe images' camera). Decodes the images when they are compact or on disk.
  odometry::FramePyramid keyframe_pyramid(const Keyframe& keyframe, const PinholeCamera& camera) const;

  const odometry::Tracker& tracker() const { return tracker_; }
  const PinholeCamera& model_camera() const { return model_camera_; }

 private:
  odometry::Tracker tracker_;
  PinholeCamera model_camera_;
};

}  // namespace fdslam::pipeline
