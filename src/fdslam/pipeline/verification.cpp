#include "fdslam/pipeline/verification.hpp"

#include "fdslam/core/se3.hpp"

namespace fdslam::pipeline {

namespace {

odometry::TrackerConfig with_fixed_normal_gate(odometry::TrackerConfig c) {
  c.widen_normal_gate = false;
  return c;
}

}  // namespace

AlignmentVerifier::AlignmentVerifier(const odometry::TrackerConfig& tracker,
                                     const PinholeCamera& model_camera)
    : tracker_(with_fixed_normal_gate(tracker)), model_camera_(model_camera) {}

AlignmentCheck AlignmentVerifier::verify_alignment(const map::VolumeHandle& target,
                                                   const Pose& T_target_guess,
                                                   const odometry::FramePyramid& view,
                                                   double min_inlier_fraction, SurfaceImage& scratch) const {
  target.pin()->raycast(model_camera_, T_target_guess, scratch);
  const odometry::TrackingResult r = tracker_.track(scratch, view, Pose::Identity());
  AlignmentCheck check;
  check.tracked = r.ok();
  check.reason = r.reason;
  check.inlier_fraction = r.inlier_fraction;
  check.T_target_view = compose(T_target_guess, r.T_model_camera);  // Eq. (1)
  check.accepted = check.tracked && r.inlier_fraction >= min_inlier_fraction;
  return check;
}

odometry::FramePyramid AlignmentVerifier::keyframe_pyramid(const Keyframe& keyframe,
                                                           const PinholeCamera& camera) const {
  const KeyframeImages::Images images = keyframe.images->get();
  return odometry::build_pyramid(images.depth, images.colour, camera, tracker_.config().levels,
                                 cv::Size(model_camera_.width, model_camera_.height));
}

}  // namespace fdslam::pipeline
