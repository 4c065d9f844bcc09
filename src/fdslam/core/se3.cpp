#include "fdslam/core/se3.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace fdslam {

Pose pose_from_tq(const Vec3& t, const Quat& q) {
  Pose T = Pose::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

double rotation_angle(const Mat3& R) {
  const double c = std::clamp((R.trace() - 1.0) * 0.5, -1.0, 1.0);
  return std::acos(c);
}

bool within(const Pose& T, double metres, double degrees) {
  return T.translation().norm() <= metres && rotation_angle(T.linear()) <= degrees * (M_PI / 180.0);
}

Mat3 so3_exp(const Vec3& omega) {
  const double theta = omega.norm();
  if (theta < 1e-12) return Mat3::Identity();
  return Eigen::AngleAxisd(theta, omega / theta).toRotationMatrix();
}

Vec3 so3_log(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Mat3 orthonormalize(const Mat3& R) {
  const Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 out = svd.matrixU() * svd.matrixV().transpose();
  if (out.determinant() < 0.0) {
    Mat3 D = Mat3::Identity();
    D(2, 2) = -1.0;
    out = svd.matrixU() * D * svd.matrixV().transpose();
  }
  return out;
}

bool is_finite(const Pose& T) {
  return T.matrix().allFinite();
}

}  // namespace fdslam
