#include "fdslam/backend/pose_block.hpp"

#include <ceres/product_manifold.h>

namespace fdslam::backend {

PoseBlock to_block(const Pose& T_world_keyframe) {
  const Pose T_kw = T_world_keyframe.inverse(Eigen::Isometry);
  const Quat q(T_kw.linear());
  const Vec3 t = T_kw.translation();
  return {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z()};
}

Pose from_block(const PoseBlock& b) {
  Pose T_kw = Pose::Identity();
  T_kw.linear() = Quat(b[3], b[0], b[1], b[2]).normalized().toRotationMatrix();
  T_kw.translation() = Vec3(b[4], b[5], b[6]);
  return T_kw.inverse(Eigen::Isometry);
}

std::unique_ptr<ceres::Manifold> make_pose_manifold() {
  using PoseManifold = ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>;
  return std::make_unique<PoseManifold>();
}

}  // namespace fdslam::backend
