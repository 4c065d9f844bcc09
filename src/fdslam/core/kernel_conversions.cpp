#include "fdslam/core/kernel_conversions.hpp"

namespace fdslam::kernels {

RigidF to_rigid_f(const Pose& T) {
  RigidF out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.r[3 * i + j] = static_cast<float>(T.linear()(i, j));
    out.t[i] = static_cast<float>(T.translation()(i));
  }
  return out;
}

CameraF to_camera_f(const PinholeCamera& c) {
  return {static_cast<float>(c.fx),
          static_cast<float>(c.fy),
          static_cast<float>(c.cx),
          static_cast<float>(c.cy),
          c.width,
          c.height};
}

}  // namespace fdslam::kernels
