#include "fdslam/pipeline/verification.hpp"

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"

namespace fdslam::pipeline {

namespace {

odometry::TrackerConfig with_fixed_normal_gate(odometry::TrackerConfig c) {
  c.widen_normal_gate = false;
  return c;
}

}  // namespace

void VerificationConfig::validate() const {
  if (!(min_inlier_fraction > 0.0) || min_inlier_fraction > 1.0)
    throw InputError("verification.min_inlier_fraction must be in (0, 1]");
  if (!(agree_translation > 0.0) || !(agree_rotation_deg > 0.0))
    throw InputError("verification.agree_translation and agree_rotation_deg must be positive");
}

AlignmentVerifier::AlignmentVerifier(const odometry::TrackerConfig& tracker,
                                     const PinholeCamera& model_camera, const VerificationConfig& config)
    : tracker_(with_fixed_normal_gate(tracker)), model_camera_(model_camera), config_(config) {
  config_.validate();
}

AlignmentCheck AlignmentVerifier::verify_alignment(const map::VolumeHandle& target,
                                                   const Pose& T_target_guess,
                                                   const odometry::FramePyramid& view,
                                                   SurfaceImage& scratch) const {
  target.pin()->raycast(model_camera_, T_target_guess, scratch);
  const odometry::TrackingResult r = tracker_.track(scratch, view, Pose::Identity());
  AlignmentCheck check;
  check.tracked = r.ok();
  check.reason = r.reason;
  check.inlier_fraction = r.inlier_fraction;
  check.T_target_view = compose(T_target_guess, r.T_model_camera);  // Eq. (1)
  check.accepted = check.tracked && r.inlier_fraction >= config_.min_inlier_fraction;
  return check;
}

bool AlignmentVerifier::agree(const Pose& T_a_b_1, const Pose& T_b_a_2) const {
  return within(T_a_b_1 * T_b_a_2, config_.agree_translation, config_.agree_rotation_deg);
}

odometry::FramePyramid AlignmentVerifier::keyframe_pyramid(const Keyframe& keyframe,
                                                           const PinholeCamera& camera) const {
  const KeyframeImages::Images images = keyframe.images->get();
  return odometry::build_pyramid(images.depth, images.colour, camera, tracker_.config().levels,
                                 cv::Size(model_camera_.width, model_camera_.height));
}

}  // namespace fdslam::pipeline
