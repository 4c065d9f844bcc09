#pragma once
// Synthetic keyframes of the default scene for the feature tests: exact depth as a point image (what a
// ray-cast of a perfect sub-map gives).
#include <cmath>
#include <numbers>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/sim/render.hpp"
#include "fdslam/sim/scene.hpp"
#include "fdslam/sim/trajectory.hpp"

namespace fdslam::features::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;

/// A pose from a translation (m) and a rotation vector given as axis * angle in degrees.
inline Pose make_pose(const Vec3& t, const Vec3& axis, double angle_deg) {
  Pose T = Pose::Identity();
  T.linear() = so3_exp(axis.normalized() * angle_deg * kDeg);
  T.translation() = t;
  return T;
}

/// Translation (m) and rotation (deg) of a^-1 b.
inline std::pair<double, double> pose_error(const Pose& a, const Pose& b) {
  const Pose d = a.inverse() * b;
  return {d.translation().norm(), rotation_angle(orthonormalize(d.linear())) / kDeg};
}

}  // namespace fdslam::features::testing
