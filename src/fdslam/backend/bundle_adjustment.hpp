#pragma once
// Bundle adjustment of keyframe poses and map points (Ceres), after ORB-SLAM2's local BA (Mur-Artal and
// Tardos, "ORB-SLAM2: an Open-Source SLAM System for Monocular, Stereo and RGB-D Cameras", T-RO 2017):
//
//   E = sum_obs rho_k( |r_obs|^2 ) + sum_rel |r_rel|^2                                                  (1)
//
//   r_obs = [ (pi(T_kw p_w) - u) / sigma_px ,  (z(T_kw p_w) - z_obs) / sigma_z ]     (depth row: RGB-D only)
//   r_rel = whitened error of T_from_to_measured^-1 * T_from_world * T_to_world^-1  (cost_functions.hpp)
//
// rho_k the Huber loss on the squared whitened norm (threshold huber_mono / huber_rgbd), T_kw =
// T_world_kf^-1, pi the pinhole projection. Depth residual: sigma_z = depth_sigma_factor * z_obs^2 *
// sigma_px (features/observation_model.hpp).
//
// Robustness as ORB-SLAM2's LocalBundleAdjustment: a first robust solve, then observations whose whitened
// squared error exceeds the chi2 95% threshold (2 dof mono, 3 dof RGB-D) or whose point is behind the camera
// are dropped and the problem is solved again; the final inlier flags are the same test at the final state.
#include <atomic>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/features/observation_model.hpp"

namespace fdslam::backend {

/// Keypoint of map point `point` seen in keyframe `keyframe`.
struct Observation {
  int keyframe = 0;
  int point = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< px
  double depth = 0.0;     ///< m, z-depth of the keypoint from the RGB-D data; <= 0: none (mono observation)
  double sigma_px = 1.0;  ///< keypoint std dev in px (ORB octave scale, 1.2^octave)

  bool has_depth() const { return depth > 0.0; }
};

/// Dense-odometry relative pose between two keyframes: T_from_to = T_world_from^-1 * T_world_to.
struct RelativePoseConstraint {
  int from = 0;
  int to = 0;
  Pose T_from_to = Pose::Identity();  ///< measured
  double sigma_translation = 0.01;    ///< m, per axis (of the translation of T_from_to, in frame `from`)
  double sigma_rotation = 0.01;       ///< rad, per axis
  /// > 0: a constraint that may be wrong (a loop): Cauchy loss rho(s) = a^2 log(1 + s / a^2) on its squared
  /// whitened residual s, a = robust_scale, so that one far from the rest of the map pulls little.
  double robust_scale = 0.0;
};

/// Plain data, filled by the feature map / pipeline. solve() optimises T_world_keyframe and p_world in place.
struct BaProblem {
  PinholeCamera camera;
  std::vector<Pose> T_world_keyframe;    ///< optimised in place
  std::vector<bool> keyframe_fixed;      ///< same size; fixed keyframes are held constant (gauge)
  std::vector<Eigen::Vector3d> p_world;  ///< map points (m, world frame), optimised in place
  std::vector<bool> point_fixed;         ///< empty = none fixed, else same size as p_world
  std::vector<Observation> observations;
  std::vector<RelativePoseConstraint> relative_poses;
};

struct BaConfig {
  double huber_mono = features::kHuberMono95;  ///< Huber threshold on the whitened 2-dof residual norm
  double huber_rgbd = features::kHuberRgbd95;  ///< the same for the 3-dof RGB-D residual
  /// Of sigma_z = depth_sigma_factor * z^2 * sigma_px (features/observation_model.hpp, where the default is
  /// explained). The residual is in depth rather than ORB-SLAM2's u_r: one pixel row and one depth row,
  /// uncorrelated, units on each.
  double depth_sigma_factor = features::kDepthSigmaFactor;
  int max_iterations = 20;     ///< Levenberg-Marquardt iterations of the first (robust) solve
  int refine_iterations = 10;  ///< of the second solve, after dropping outliers; 0 = no second solve
  int num_threads = 1;         ///< Ceres threads
  double chi2_outlier_mono = features::kChi2Mono95;  ///< outlier test on the whitened squared error, 2 dof
  double chi2_outlier_rgbd = features::kChi2Rgbd95;  ///< the same, 3 dof
  /// Free keyframes up to this count use DENSE_SCHUR (fastest for local BA), more use SPARSE_SCHUR.
  int dense_schur_max_keyframes = 40;

  /// Throws InputError for values that cannot work (non-positive thresholds, sigmas, threads, iterations).
  void validate() const;
};

struct BaSummary {
  int iterations = 0;         ///< Levenberg-Marquardt iterations, both solves
  double initial_cost = 0.0;  ///< Ceres cost (0.5 * sum rho) before the first solve
  double final_cost = 0.0;    ///< after the last solve (over the observations it kept)
  double solve_ms = 0.0;      ///< wall time of solve(), validation included
  int outliers = 0;           ///< observations flagged outliers at the final state
  /// Points (not fixed) left out of the last solve because the observations it kept do not determine them
  /// (no RGB-D and fewer than 2 mono observations): not optimised there, so they cannot make it singular.
  int unconstrained_points = 0;
  bool usable = false;     ///< every solve ended usably; when false the problem is left unchanged
  bool cancelled = false;  ///< stopped by the cancel flag (then usable is false)
  std::vector<bool> observation_inlier;  ///< per observation, the chi2 test at the final state
  /// RMS of the whitened reprojection / depth residuals of the inliers at the final state (~1 when the
  /// observation sigmas match the errors; larger: the features are noisier than modelled).
  double rms_pixel_whitened = 0.0, rms_depth_whitened = 0.0;
  std::string report;  ///< Ceres' brief report of the last solve
};

/// Throws InputError naming the problem: sizes that differ, an index out of range, a non-finite or
/// non-rigid pose, a non-finite point, pixel or depth, a non-positive sigma, no fixed keyframe while there
/// are keyframes, a bad camera.
void validate(const BaProblem& problem);

/// Validates `problem` and `config` (InputError) and minimises Eq. (1), writing the optimised poses and
/// points back into `problem` when the result is usable (else leaving it unchanged). Keyframes without
/// residuals are left as they are. `cancel`, when given and set (by another thread), stops the solve at
/// the next iteration. Thread-safety: touches only its arguments; concurrent calls on different problems are
/// safe, on the same problem are not.
BaSummary solve(BaProblem& problem, const BaConfig& config = {}, const std::atomic<bool>* cancel = nullptr);

}  // namespace fdslam::backend
