#pragma once
// Synthetic frames and pose errors shared by the odometry tests.
#include <cmath>
#include <numbers>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/core/surface_image.hpp"
#include "fdslam/odometry/motion.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/sim/render.hpp"
#include "fdslam/sim/scene.hpp"
#include "fdslam/sim/trajectory.hpp"

namespace fdslam::odometry::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;

/// 320x240 camera with the default field of view (fx = fy = 262.5).
inline PinholeCamera small_camera() {
  return PinholeCamera{}.scaled(0.5);
}

/// A pose from a translation (m) and a rotation vector given as axis * angle in degrees.
inline Pose make_pose(const Vec3& t, const Vec3& axis, double angle_deg) {
  Pose T = Pose::Identity();
  T.linear() = so3_exp(axis.normalized() * angle_deg * kDeg);
  T.translation() = t;
  return T;
}

using fdslam::pose_error;  // translation (m) and rotation (deg) of a^-1 b (core/se3.hpp)
using fdslam::PoseError;

/// The surface of one depth frame at full resolution (level 0 of build_pyramid): a model for the tests.
inline SurfaceImage surface_from_depth(const cv::Mat& depth_m, const cv::Mat& rgb,
                                       const PinholeCamera& camera) {
  return std::move(build_pyramid(depth_m, rgb, camera, 1).levels.front());
}

/// A well-conditioned view of the default scene (objects at 1-4 m, several planes and curved surfaces).
inline Pose reference_view() {
  return sim::LoopTrajectory().pose(0.1);
}

/// The relative motion used by most tests: 2 cm / 1.5 deg, a typical fast frame-to-frame step.
inline Pose typical_motion() {
  return make_pose({0.012, -0.008, 0.014}, {0.3, 1.0, -0.2}, 1.5);
}

}  // namespace fdslam::odometry::testing
