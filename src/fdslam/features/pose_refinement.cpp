#include "fdslam/features/pose_refinement.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "fdslam/core/se3.hpp"

namespace fdslam::features {

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec3r = Eigen::Vector3d;
using Mat36 = Eigen::Matrix<double, 3, 6>;

constexpr double kMinDepth = 1e-3;

/// Whitened residual (third row zero without depth) and its Jacobian with respect to a left perturbation
/// (v, w) of T_camera_world: p_c = R p_w + t -> p_c + v + w x p_c, so d p_c / d(v, w) = [I | -[p_c]x].
bool linearize(const PinholeCamera& cam, const Correspondence& c, double depth_sigma_factor,
               const Pose& T_camera_world, Vec3r& r, Mat36& J) {
  const Vec3 p = T_camera_world * c.p_world;
  if (p.z() < kMinDepth) return false;
  const double iz = 1.0 / p.z(), s = 1.0 / c.sigma_px;
  const bool rgbd = c.depth > 0.0;
  const double sz = rgbd ? 1.0 / (depth_sigma_factor * c.depth * c.depth * c.sigma_px) : 0.0;
  r << s * (cam.project(p) - c.pixel), rgbd ? sz * (p.z() - c.depth) : 0.0;
  Mat3 Jp;
  Jp << s * cam.fx * iz, 0.0, -s * cam.fx * p.x() * iz * iz, 0.0, s * cam.fy * iz,
      -s * cam.fy * p.y() * iz * iz, 0.0, 0.0, sz;
  Mat36 Jt;
  Jt << Mat3::Identity(), -(Mat3() << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0).finished();
  J = Jp * Jt;
  return true;
}

double chi2_of(const Correspondence& c, const RefinementConfig& config) {
  return c.depth > 0.0 ? config.chi2_rgbd : config.chi2_mono;
}

double huber_weight(double r_norm, double delta) {
  return r_norm <= delta ? 1.0 : delta / r_norm;
}

/// Applies the left perturbation: T <- exp(w) [R t] + (0, v).
Pose apply(const Vec6& xi, const Pose& T) {
  Pose out = Pose::Identity();
  const Mat3 dR = so3_exp(xi.tail<3>());
  out.linear() = orthonormalize(dR * T.linear());
  out.translation() = dR * T.translation() + xi.head<3>();
  return out;
}

/// Gauss-Newton iterations over the correspondences marked active; false when the system is singular.
bool gauss_newton(const PinholeCamera& cam, const std::vector<Correspondence>& cs,
                  const std::vector<bool>& active, const RefinementConfig& config, Pose& T_camera_world) {
  for (int it = 0; it < config.iterations; ++it) {
    Mat6 H = Mat6::Zero();
    Vec6 g = Vec6::Zero();
    for (std::size_t i = 0; i < cs.size(); ++i) {
      Vec3r r;
      Mat36 J;
      if (!active[i] || !linearize(cam, cs[i], config.depth_sigma_factor, T_camera_world, r, J)) continue;
      const double w = huber_weight(r.norm(), std::sqrt(chi2_of(cs[i], config)));
      H.noalias() += w * J.transpose() * J;
      g.noalias() += w * J.transpose() * r;
    }
    const Eigen::SelfAdjointEigenSolver<Mat6> eig(H);
    if (!(eig.eigenvalues()(0) > 1e-9 * eig.eigenvalues()(5))) return false;
    const Vec6 xi = -H.ldlt().solve(g);
    T_camera_world = apply(xi, T_camera_world);
    if (xi.norm() < 1e-9) break;
  }
  return true;
}

/// Marks inliers by the chi-square test at the current pose; returns their number.
int classify(const PinholeCamera& cam, const std::vector<Correspondence>& cs, const Pose& T_camera_world,
             const RefinementConfig& config, std::vector<bool>& inlier) {
  int n = 0;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    Vec3r r;
    Mat36 J;
    inlier[i] = linearize(cam, cs[i], config.depth_sigma_factor, T_camera_world, r, J) &&
                r.squaredNorm() <= chi2_of(cs[i], config);
    n += inlier[i];
  }
  return n;
}

}  // namespace

PoseRefinement refine_pose(const PinholeCamera& camera, const std::vector<Correspondence>& correspondences,
                           const Pose& guess, const RefinementConfig& config) {
  PoseRefinement out;
  out.T_world_camera = guess;
  out.inlier.assign(correspondences.size(), true);
  if (static_cast<int>(correspondences.size()) < config.min_inliers) {
    out.inliers = classify(camera, correspondences, guess.inverse(), config, out.inlier);
    return out;
  }
  Pose T_camera_world = guess.inverse();
  bool solvable = true;
  for (int round = 0; round < config.rounds && solvable; ++round) {
    solvable = gauss_newton(camera, correspondences, out.inlier, config, T_camera_world);
    out.inliers = classify(camera, correspondences, T_camera_world, config, out.inlier);
    if (out.inliers < config.min_inliers) break;
  }
  out.ok = solvable && out.inliers >= config.min_inliers;
  if (out.ok)
    out.T_world_camera = T_camera_world.inverse();
  else  // report the flags at the pose that is returned
    out.inliers = classify(camera, correspondences, guess.inverse(), config, out.inlier);
  return out;
}

}  // namespace fdslam::features
