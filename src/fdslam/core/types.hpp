#pragma once
// Frame convention, written once for the whole project:
//   A transform T_a_b maps points expressed in frame b into frame a: p_a = T_a_b * p_b.
//   Names read right to left, so T_world_submap * T_submap_camera = T_world_camera.
//   Camera frame: x right, y down, z forward (optical axis), as in OpenCV and TUM RGB-D.
//   Units: metres, radians, seconds. Depth images hold z-depth in metres (float), 0 = invalid.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fdslam {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
/// A twist xi = (upsilon, omega): translation part first (m), then rotation (rad, axis-angle).
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Quat = Eigen::Quaterniond;
/// A rigid transform (rotation + translation), named by its frames, e.g. T_world_camera.
using Pose = Eigen::Isometry3d;

}  // namespace fdslam
