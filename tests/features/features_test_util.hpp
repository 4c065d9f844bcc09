#pragma once
// Synthetic keyframes of the default scene for the feature tests: exact depth as a point image (what a
// ray-cast of a perfect sub-map gives).
#include <cmath>
#include <limits>
#include <numbers>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/sim/render.hpp"
#include "fdslam/sim/scene.hpp"
#include "fdslam/sim/trajectory.hpp"

namespace fdslam::features::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;

/// p_camera per pixel from z-depth (0 -> NaN).
inline cv::Mat points_from_depth(const cv::Mat& depth, const PinholeCamera& camera) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat points(depth.size(), CV_32FC3);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      const Vec3 p = camera.unproject(u, v, z);
      points.at<cv::Vec3f>(v, u) =
          z > 0.0f ? cv::Vec3f(float(p.x()), float(p.y()), float(p.z())) : cv::Vec3f(nan, nan, nan);
    }
  return points;
}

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
