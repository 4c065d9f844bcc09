#pragma once
// The Ceres parameter block of a keyframe pose. We optimise T_keyframe_world (not T_world_keyframe), so a
// world point maps into the camera as p_c = R p_w + t and the reprojection Jacobians stay short.
// Layout: [qx qy qz qw tx ty tz], Eigen's quaternion order; manifold: EigenQuaternionManifold x R^3, i.e.
// q <- q * exp(delta_theta / 2) (right perturbation of the rotation), t <- t + delta_t.
#include <array>
#include <memory>

#include <ceres/manifold.h>

#include "fdslam/core/types.hpp"

namespace fdslam::backend {

using PoseBlock = std::array<double, 7>;

/// Block of T_keyframe_world = T_world_keyframe^-1.
PoseBlock to_block(const Pose& T_world_keyframe);
/// T_world_keyframe from a block (the quaternion is normalised).
Pose from_block(const PoseBlock& block);
/// The manifold of a PoseBlock (6 tangent dimensions).
std::unique_ptr<ceres::Manifold> make_pose_manifold();

}  // namespace fdslam::backend
