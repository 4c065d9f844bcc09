#pragma once
// The constant-velocity motion model of the tracker's guess (the SE(3) maths itself: core/se3.hpp).
#include "fdslam/core/types.hpp"

namespace fdslam::odometry {

/// Constant-velocity prediction of the next world pose from the two previous ones (T_world_camera of
/// frames k-2 and k-1): the last relative motion, expressed in the camera frame, repeated:
/// T_k = T_{k-1} * (T_{k-2}^-1 * T_{k-1}).
Pose predict_constant_velocity(const Pose& T_prev2, const Pose& T_prev1);

}  // namespace fdslam::odometry
