#include "fdslam/odometry/motion.hpp"

#include "fdslam/core/se3.hpp"

namespace fdslam::odometry {

Pose predict_constant_velocity(const Pose& T_prev2, const Pose& T_prev1) {
  return compose(T_prev1, T_prev2.inverse() * T_prev1);
}

}  // namespace fdslam::odometry
