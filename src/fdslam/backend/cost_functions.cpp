#include "fdslam/backend/cost_functions.hpp"

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Geometry>

namespace fdslam::backend {
namespace {

Mat3 skew(const Vec3& a) {
  Mat3 S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

/// R(q) p of Eq. (2) and its Jacobians in the ambient quaternion (x, y, z, w) and in p.
struct Rotated {
  Vec3 p_rotated;
  Eigen::Matrix<double, 3, 4> d_q;
  Mat3 d_p;
};

Rotated rotate(const double* q, const Vec3& p) {
  const Eigen::Map<const Vec3> v(q);
  const double w = q[3];
  const Vec3 v_x_p = v.cross(p);
  Rotated out;
  out.p_rotated = p + 2.0 * w * v_x_p + 2.0 * v.cross(v_x_p);
  out.d_q.leftCols<3>() =
      -2.0 * w * skew(p) + 2.0 * (v * p.transpose() + v.dot(p) * Mat3::Identity() - 2.0 * p * v.transpose());
  out.d_q.col(3) = 2.0 * v_x_p;
  const Mat3 V = skew(v);
  out.d_p = Mat3::Identity() + 2.0 * w * V + 2.0 * V * V;
  return out;
}

}  // namespace

template <int kResiduals>
ReprojectionCost<kResiduals>::ReprojectionCost(const PinholeCamera& camera, const Eigen::Vector2d& pixel,
                                               double sigma_px, double depth, double sigma_z)
    : fx_(camera.fx),
      fy_(camera.fy),
      cx_(camera.cx),
      cy_(camera.cy),
      pixel_(pixel),
      inv_sigma_px_(1.0 / sigma_px),
      depth_(depth),
      inv_sigma_z_(kResiduals == 3 ? 1.0 / sigma_z : 0.0) {}

template <int kResiduals>
bool ReprojectionCost<kResiduals>::Evaluate(double const* const* parameters, double* residuals,
                                            double** jacobians) const {
  const double* pose = parameters[0];
  const Rotated rot = rotate(pose, Eigen::Map<const Vec3>(parameters[1]));
  const Vec3 p_c = rot.p_rotated + Eigen::Map<const Vec3>(pose + 4);
  if (!(p_c.z() > kMinPointDepth)) return false;  // behind the camera: no projection
  const double iz = 1.0 / p_c.z();
  residuals[0] = (fx_ * p_c.x() * iz + cx_ - pixel_.x()) * inv_sigma_px_;
  residuals[1] = (fy_ * p_c.y() * iz + cy_ - pixel_.y()) * inv_sigma_px_;
  if constexpr (kResiduals == 3) residuals[2] = (p_c.z() - depth_) * inv_sigma_z_;
  if (jacobians == nullptr) return true;

  Eigen::Matrix<double, kResiduals, 3> d_pc = Eigen::Matrix<double, kResiduals, 3>::Zero();  // d r / d p_c
  const double sx = fx_ * iz * inv_sigma_px_, sy = fy_ * iz * inv_sigma_px_;
  d_pc.row(0) << sx, 0.0, -sx * p_c.x() * iz;
  d_pc.row(1) << 0.0, sy, -sy * p_c.y() * iz;
  if constexpr (kResiduals == 3) d_pc(2, 2) = inv_sigma_z_;
  if (jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, kResiduals, 7, Eigen::RowMajor>> J(jacobians[0]);
    J.template leftCols<4>() = d_pc * rot.d_q;
    J.template rightCols<3>() = d_pc;
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, kResiduals, 3, Eigen::RowMajor>> J(jacobians[1]);
    J = d_pc * rot.d_p;
  }
  return true;
}

template class ReprojectionCost<2>;
template class ReprojectionCost<3>;

double depth_sigma(const Observation& obs, const BaConfig& config) {
  return config.depth_sigma_factor * obs.depth * obs.depth * obs.sigma_px;
}

ceres::CostFunction* make_reprojection_cost(const PinholeCamera& camera, const Observation& obs,
                                            const BaConfig& config) {
  if (!obs.has_depth()) return new MonoReprojectionCost(camera, obs.pixel, obs.sigma_px, 0.0, 1.0);
  return new RgbdReprojectionCost(camera, obs.pixel, obs.sigma_px, obs.depth, depth_sigma(obs, config));
}

namespace {

/// Functor of the relative-pose residual (cost_functions.hpp).
struct RelativePoseError {
  Quat q_measured;
  Vec3 t_measured;
  double inv_sigma_t, inv_sigma_r;

  template <typename T>
  bool operator()(const T* from, const T* to, T* residuals) const {
    using QuatT = Eigen::Quaternion<T>;
    using Vec3T = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const QuatT> q_fw(from), q_tw(to);
    const Eigen::Map<const Vec3T> t_fw(from + 4), t_tw(to + 4);
    const QuatT q_ft = q_fw * q_tw.conjugate();  // T_from_world * T_world_to
    const Vec3T t_ft = t_fw - q_ft * t_tw;
    const QuatT q_inv = q_measured.conjugate().cast<T>();
    QuatT q_e = q_inv * q_ft;  // E = T_measured^-1 * T_from_to
    const Vec3T t_e = q_inv * (t_ft - t_measured.cast<T>());
    if (q_e.w() < T(0.0)) q_e.coeffs() = -q_e.coeffs();  // same rotation, small vector part
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residuals);
    r.template head<3>() = t_e * T(inv_sigma_t);
    r.template tail<3>() = q_e.vec() * T(2.0 * inv_sigma_r);
    return true;
  }
};

}  // namespace

ceres::CostFunction* make_relative_pose_cost(const RelativePoseConstraint& c) {
  auto* error = new RelativePoseError{Quat(c.T_from_to.linear()), c.T_from_to.translation(),
                                      1.0 / c.sigma_translation, 1.0 / c.sigma_rotation};
  return new ceres::AutoDiffCostFunction<RelativePoseError, 6, 7, 7>(error);
}

}  // namespace fdslam::backend
