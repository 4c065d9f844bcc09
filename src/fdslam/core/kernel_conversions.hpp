#pragma once
// Double-precision Eigen / fdslam types to the kernels' float types (kernel_math.hpp).
#include "fdslam/core/camera.hpp"
#include "fdslam/core/kernel_math.hpp"
#include "fdslam/core/types.hpp"

namespace fdslam::kernels {

RigidF to_rigid_f(const Pose& T);
CameraF to_camera_f(const PinholeCamera& camera);

}  // namespace fdslam::kernels
