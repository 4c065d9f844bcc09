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

PoseError pose_error(const Pose& a, const Pose& b) {
  const Pose d = a.inverse() * b;
  return {d.translation().norm(), rotation_angle(d.linear()) * 180.0 / M_PI};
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

Pose se3_exp(const Vec6& xi) {
  const Vec3 upsilon = xi.head<3>(), omega = xi.tail<3>();
  const double theta = omega.norm();
  Mat3 W;
  W << 0.0, -omega.z(), omega.y(), omega.z(), 0.0, -omega.x(), -omega.y(), omega.x(), 0.0;
  Mat3 V = Mat3::Identity();
  if (theta < 1e-8) {
    V += 0.5 * W;  // series to first order
  } else {
    const double t2 = theta * theta;
    V += (1.0 - std::cos(theta)) / t2 * W + (theta - std::sin(theta)) / (t2 * theta) * W * W;
  }
  Pose T = Pose::Identity();
  T.linear() = so3_exp(omega);
  T.translation() = V * upsilon;
  return T;
}

Pose compose(const Pose& a, const Pose& b) {
  return orthonormalize(a * b);
}

Pose orthonormalize(const Pose& T) {
  Pose out = T;
  out.linear() = orthonormalize(T.linear());
  return out;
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
