#include "fdslam/odometry/tracker.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/odometry/linearize.hpp"
#include "fdslam/odometry/motion.hpp"

namespace fdslam::odometry {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

LinearizeParams level_params(const TrackerConfig& c, int level) {
  LinearizeParams p;
  p.max_distance =
      static_cast<float>(c.max_correspondence_distance * std::pow(c.coarse_distance_factor, level));
  const double angle = std::min(89.0, c.max_normal_angle_deg * std::pow(c.coarse_normal_angle_factor, level));
  p.min_normal_cos = static_cast<float>(std::cos(angle * kDegree));
  p.huber_geometric = static_cast<float>(c.huber_geometric);
  p.huber_photometric = static_cast<float>(c.huber_photometric);
  p.weight_geometric = static_cast<float>(c.geometric_weight);
  p.weight_photometric =
      static_cast<float>(c.photometric_weight * std::pow(c.photometric_level_factor, level));
  p.inverse_depth_power = static_cast<float>(c.inverse_depth_power);
  p.photometric_inverse_depth_power = static_cast<float>(c.photometric_inverse_depth_power);
  return p;
}

std::size_t min_inliers_at(const TrackerConfig& c, int level) {
  return std::max<std::size_t>(12, c.min_inliers >> (2 * level));
}

/// Condition number of H with the rotation block scaled by the inliers' mean depth d: S H S with
/// S = diag(1, 1, 1, 1/d, 1/d, 1/d), so a rotation of 1/d rad and a translation of 1 m weigh alike.
double condition_number(const NormalEquations& ne) {
  const double d = ne.inliers ? std::max(0.1, ne.sum_depth / static_cast<double>(ne.inliers)) : 1.0;
  Eigen::Matrix<double, 6, 1> s;
  s << 1.0, 1.0, 1.0, 1.0 / d, 1.0 / d, 1.0 / d;
  const Eigen::Matrix<double, 6, 6> A = s.asDiagonal() * ne.hessian() * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(A, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(5);
  return lo > 0.0 ? hi / lo : std::numeric_limits<double>::infinity();
}

bool converged(const Vec6& xi, const TrackerConfig& c) {
  return xi.head<3>().norm() < c.convergence_translation && xi.tail<3>().norm() < c.convergence_rotation;
}

bool far_from_guess(const Pose& T, const Pose& guess, const TrackerConfig& c) {
  const Pose d = guess.inverse() * T;
  return !is_finite(T) || d.translation().norm() > c.max_translation_from_guess ||
         rotation_angle(d.linear()) > c.max_rotation_from_guess_deg * kDegree;
}

void fill_statistics(const NormalEquations& ne, double condition, TrackingResult& r) {
  r.inliers = ne.inliers;
  r.inlier_fraction = ne.valid ? static_cast<double>(ne.inliers) / static_cast<double>(ne.valid) : 0.0;
  r.geometric_rmse = ne.inliers ? std::sqrt(ne.sum_sq_geometric / static_cast<double>(ne.inliers)) : 0.0;
  r.photometric_rmse = ne.photometric_count
                           ? std::sqrt(ne.sum_sq_photometric / static_cast<double>(ne.photometric_count))
                           : 0.0;
  r.condition_number = condition;
  r.information = ne.hessian();
}

/// The failure the final level-0 system shows (None when tracking is good).
LostReason final_check(const TrackerConfig& c, const NormalEquations& ne, const TrackingResult& r) {
  if (r.inlier_fraction < c.min_inlier_fraction) return LostReason::TooFewInliers;
  if (r.geometric_rmse > c.max_geometric_rmse) return LostReason::LargeResidual;
  if (ne.photometric_count > 0 && r.photometric_rmse > c.max_photometric_rmse)
    return LostReason::LargeResidual;
  return LostReason::None;
}

void check_inputs(const TrackerConfig& c, const SurfaceImage& model, const FramePyramid& frame) {
  validate_surface(model, "odometry model");
  if (static_cast<int>(frame.levels.size()) < c.levels)
    throw InputError("odometry: the frame pyramid has " + std::to_string(frame.levels.size()) +
                     " levels, the tracker needs " + std::to_string(c.levels));
  for (const SurfaceImage& level : frame.levels) validate_surface(level, "odometry frame pyramid level");
}

/// State of one track() call while it runs.
struct Solve {
  const TrackerConfig& config;
  const Pose guess;
  TrackingResult result;
  NormalEquations last;  ///< the latest linearisation
  double condition = 0.0;

  /// Gauss-Newton on one level; returns the failure, if any.
  LostReason run_level(const ModelLevel& model, const SurfaceImage& frame, int level) {
    const LinearizeParams params = level_params(config, level);
    for (int it = 0; it < config.iterations[level]; ++it) {
      last = linearize(model, frame, result.T_model_camera, params);
      ++result.iterations;
      if (last.inliers < min_inliers_at(config, level)) return LostReason::TooFewInliers;
      condition = condition_number(last);
      if (!(condition <= config.max_condition_number)) return LostReason::IllConditioned;
      const Vec6 xi = -last.hessian().ldlt().solve(last.gradient());  // Gauss-Newton step
      if (!xi.allFinite()) return LostReason::Diverged;
      result.T_model_camera = se3_exp(xi) * result.T_model_camera;  // left update (kernels.hpp)
      if (far_from_guess(result.T_model_camera, guess, config)) return LostReason::Diverged;
      if (converged(xi, config)) break;
    }
    return LostReason::None;
  }

  TrackingResult finish(LostReason reason) {
    fill_statistics(last, condition, result);
    if (reason == LostReason::None) reason = final_check(config, last, result);
    result.reason = reason;
    result.state = reason == LostReason::None ? TrackingState::Ok : TrackingState::Lost;
    return result;
  }
};

}  // namespace

void TrackerConfig::validate() const {
  auto fail = [](const std::string& what) { throw InputError("odometry tracker config: " + what); };
  if (levels < 1 || levels > kMaxLevels) fail("levels must be in 1.." + std::to_string(kMaxLevels));
  for (int l = 0; l < levels; ++l)
    if (iterations[l] < 1) fail("iterations must be >= 1 on every used level");
  if (!(geometric_weight >= 0.0) || !(photometric_weight >= 0.0)) fail("term weights must be >= 0");
  if (geometric_weight == 0.0 && photometric_weight == 0.0)
    fail("geometric and photometric weight are both 0");
  if (!(huber_geometric > 0.0) || !(huber_photometric > 0.0)) fail("Huber scales must be > 0");
  if (!(max_correspondence_distance > 0.0) || !(coarse_distance_factor >= 1.0))
    fail("max_correspondence_distance must be > 0 and coarse_distance_factor >= 1");
  if (!(photometric_level_factor > 0.0 && photometric_level_factor <= 1.0))
    fail("photometric_level_factor must be in (0, 1]");
  if (!(max_normal_angle_deg > 0.0 && max_normal_angle_deg <= 180.0))
    fail("max_normal_angle_deg must be in (0, 180]");
  if (!(coarse_normal_angle_factor >= 1.0) || !std::isfinite(coarse_normal_angle_factor))
    fail("coarse_normal_angle_factor must be >= 1");
  if (!(inverse_depth_power >= 0.0)) fail("inverse_depth_power must be >= 0");
  if (!(photometric_inverse_depth_power >= 0.0)) fail("photometric_inverse_depth_power must be >= 0");
}

std::string to_string(LostReason reason) {
  switch (reason) {
    case LostReason::None:
      return "none";
    case LostReason::NoDepth:
      return "no depth";
    case LostReason::TooFewInliers:
      return "too few inliers";
    case LostReason::LargeResidual:
      return "large residual";
    case LostReason::IllConditioned:
      return "ill-conditioned";
    case LostReason::Diverged:
      return "diverged";
    case LostReason::Unconfirmed:
      return "unconfirmed";
  }
  return "unknown";
}

Tracker::Tracker(const TrackerConfig& config) : config_(config) {
  config_.validate();
}

TrackingResult Tracker::track(const SurfaceImage& model, const FramePyramid& frame,
                              const Pose& T_model_camera_guess) const {
  check_inputs(config_, model, frame);
  Pose guess = T_model_camera_guess;
  // A guess chained from many products drifts off SO(3); iterating on it would carry the drift into the
  // result (and, fed back as the next guess, double it every frame). Project it first.
  if (is_finite(guess)) guess.linear() = orthonormalize(guess.linear());
  Solve solve{config_, guess, {}, {}, 0.0};
  solve.result.T_model_camera = guess;
  if (frame.levels.front().num_valid() == 0) return solve.finish(LostReason::NoDepth);
  if (!is_finite(guess)) return solve.finish(LostReason::Diverged);
  // `used` shares the model's buffers; without the photometric term it drops the intensity, so that no
  // intensity pyramid or gradients are built.
  SurfaceImage used = model;
  if (config_.photometric_weight == 0.0) used.intensity.release();
  const std::vector<SurfaceImage> models = build_model_pyramid(used, config_.levels);
  for (int level = config_.levels - 1; level >= 0; --level) {
    const LostReason reason = solve.run_level(prepare_model_level(models[level]), frame.levels[level], level);
    if (reason != LostReason::None) return solve.finish(reason);
  }
  return solve.finish(LostReason::None);
}

}  // namespace fdslam::odometry
