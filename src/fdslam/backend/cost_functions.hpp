#pragma once
// The residuals of bundle_adjustment.hpp Eq. (1), as Ceres cost functions on PoseBlock (T_keyframe_world,
// pose_block.hpp) and 3-vector map points. Residuals are whitened (divided by their sigma), so a squared
// norm is a chi2 value.
#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "fdslam/backend/bundle_adjustment.hpp"
#include "fdslam/core/camera.hpp"

namespace fdslam::backend {

/// Points nearer than this to the camera plane (m, z in the keyframe) make Evaluate fail: behind the camera.
inline constexpr double kMinPointDepth = 1e-3;

/// Reprojection residual with analytic Jacobians, parameters (PoseBlock, p_world):
///   p_c = R(q) p_w + t,  R(q) p = p + 2 w (v x p) + 2 v x (v x p)  for q = (v, w)                      (2)
///   r_uv = ([fx x/z + cx, fy y/z + cy] - u_obs) / sigma_px,   r_z = (z - z_obs) / sigma_z (kResiduals 3)
/// Jacobians: d r / d p_c (the pinhole's, whitened) times d p_c / d(q, t) = [d(R p_w)/dq, I] and
/// d p_c / d p_w = R, with d(R p)/dw = 2 v x p, d(R p)/dv = -2 w [p]_x + 2 (v p^T + (v.p) I - 2 p v^T)
/// (the derivatives of (2) in the ambient quaternion; Ceres maps them to the tangent by the manifold).
template <int kResiduals>
class ReprojectionCost final : public ceres::SizedCostFunction<kResiduals, 7, 3> {
  static_assert(kResiduals == 2 || kResiduals == 3);

 public:
  /// `sigma_z` is used only when kResiduals == 3.
  ReprojectionCost(const PinholeCamera& camera, const Eigen::Vector2d& pixel, double sigma_px, double depth,
                   double sigma_z);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  double fx_, fy_, cx_, cy_;
  Eigen::Vector2d pixel_;
  double inv_sigma_px_, depth_, inv_sigma_z_;
};

using MonoReprojectionCost = ReprojectionCost<2>;
using RgbdReprojectionCost = ReprojectionCost<3>;

/// sigma_z of an RGB-D observation (BaConfig::depth_sigma_factor).
double depth_sigma(const Observation& obs, const BaConfig& config);

/// The cost function of one observation (mono or RGB-D by obs.has_depth()); the caller owns it.
ceres::CostFunction* make_reprojection_cost(const PinholeCamera& camera, const Observation& obs,
                                            const BaConfig& config);

/// Relative-pose residual (autodiff; there are few), parameters (PoseBlock from, PoseBlock to):
///   T_from_to = T_from_world * T_to_world^-1,  E = T_measured^-1 * T_from_to = (q_e, t_e)
///   r = [ t_e / sigma_translation ,  2 vec(q_e) / sigma_rotation ]   (q_e with w >= 0; 2 vec(q) ~
///   angle-axis)
ceres::CostFunction* make_relative_pose_cost(const RelativePoseConstraint& constraint);

}  // namespace fdslam::backend
