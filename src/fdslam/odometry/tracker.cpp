#include "fdslam/odometry/tracker.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "fdslam/core/error.hpp"
#include "fdslam/core/name_table.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/odometry/linearize.hpp"
#include "fdslam/odometry/motion.hpp"
#include "fdslam/odometry/tracker_fields.hpp"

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
  p.gain_sums = c.photometric_affine;
  p.residual_histograms = c.robust_term_scales;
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

double inlier_fraction(const NormalEquations& ne) {
  return ne.valid ? static_cast<double>(ne.inliers) / static_cast<double>(ne.valid) : 0.0;
}

void fill_statistics(const NormalEquations& ne, double condition, TrackingResult& r) {
  r.inliers = ne.inliers;
  r.inlier_fraction = inlier_fraction(ne);
  r.overlap_agreement =
      ne.on_model ? static_cast<double>(ne.inliers) / static_cast<double>(ne.on_model) : 0.0;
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

void check_frame(const TrackerConfig& c, const FramePyramid& frame) {
  if (static_cast<int>(frame.levels.size()) < c.levels)
    throw InputError("odometry: the frame pyramid has " + std::to_string(frame.levels.size()) +
                     " levels, the tracker needs " + std::to_string(c.levels));
  for (const SurfaceImage& level : frame.levels) validate_surface(level, "odometry frame pyramid level");
}

/// The guess projected onto SE(3).
Pose start_pose(const Pose& T_model_camera_guess) {
  Pose guess = T_model_camera_guess;
  // A guess chained from many products drifts off SO(3); iterating on it would carry the drift into the
  // result (and, fed back as the next guess, double it every frame). Project it first.
  if (is_finite(guess)) guess = orthonormalize(guess);
  return guess;
}

/// The model pyramid, each level prepared once (intensity gradients) for every solve of one call. Without
/// the photometric term the intensity is dropped, so that no intensity pyramid or gradients are built.
std::vector<ModelLevel> prepare_models(const TrackerConfig& c, const SurfaceImage& model) {
  SurfaceImage used = model;  // shares the model's buffers
  if (c.photometric_weight == 0.0) used.intensity.release();
  std::vector<ModelLevel> levels;
  for (const SurfaceImage& surface : build_model_pyramid(used, c.levels))
    levels.push_back(prepare_model_level(surface));
  return levels;
}

/// The guess, then the guess moved by +-k steps along each axis of the camera frame (WideSearchConfig).
std::vector<Pose> wide_starts(const Pose& guess, const WideSearchConfig& w) {
  std::vector<Pose> starts{guess};
  for (int k = 1; k <= w.rings; ++k)
    for (int axis = 0; axis < 6; ++axis)
      for (const double sign : {-1.0, 1.0}) {
        Vec6 xi = Vec6::Zero();  // (upsilon, omega)
        xi(axis) = sign * k * (axis < 3 ? w.translation_step : w.rotation_step_deg * kDegree);
        starts.push_back(guess * se3_exp(xi));  // right product: about the camera's own centre
      }
  return starts;
}

/// State of one track() call while it runs.
struct Solve {
  const TrackerConfig& config;
  const Pose guess;
  TrackingResult result;
  NormalEquations last;  ///< the latest linearisation
  double condition = 0.0;
  std::optional<TermScales> scales = {};  ///< measured (TrackerConfig::robust_term_scales), once measured

  /// Gauss-Newton on one level with its parameters (or `params`); returns the failure, if any.
  LostReason run_level(const ModelLevel& model, const SurfaceImage& frame, int level) {
    return run_level(model, frame, level, level_params(config, level));
  }
  LostReason run_level(const ModelLevel& model, const SurfaceImage& frame, int level,
                       LinearizeParams params) {
    const LinearizeParams fixed = params;
    for (int it = 0; it < config.iterations[level]; ++it) {
      params.gain = static_cast<float>(result.photometric_gain);
      if (scales) apply_scales(fixed, *scales, params);
      last = linearize(model, frame, result.T_model_camera, params);
      if (config.photometric_affine) update_gain(last.brightness);
      if (config.robust_term_scales) update_scales(last);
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

  /// True when level 0 converged but the fixed normal gate leaves too few inliers for the final check:
  /// the frame would be lost (TrackerConfig::widen_normal_gate).
  bool would_lose_to_normal_gate() const {
    return config.widen_normal_gate && inlier_fraction(last) < config.min_inlier_fraction;
  }

  /// Level 0 again from its converged pose, each depth bin gated by the spread of the matched normals
  /// measured there (normal_gate.hpp).
  LostReason rerun_widened(const ModelLevel& model, const SurfaceImage& frame) {
    LinearizeParams params = level_params(config, 0);
    params.gain = static_cast<float>(result.photometric_gain);
    params.normal_spread = true;
    const NormalEquations probe = linearize(model, frame, result.T_model_camera, params);
    params.normal_spread = false;
    NormalGateConfig g;
    g.base_angle_deg = config.max_normal_angle_deg;
    g.max_angle_deg = std::max(config.max_normal_angle_deg, config.max_widened_normal_angle_deg);
    g.spread_factor = config.normal_spread_factor;
    const std::array<float, kGateDepthBins> gate = widened_normal_gate(probe.spread, g);
    params.min_normal_cos_by_depth = gate.data();  // read by run_level's linearisations only
    result.widened_normal_gate = true;
    return run_level(model, frame, 0, params);
  }

  /// The term scales for the next linearisation from the last one's residuals (TrackerConfig::
  /// robust_term_scales); the coarsest level's first linearisation uses the fixed ones.
  void update_scales(const NormalEquations& ne) {
    TermScales start;
    start.huber_geometric = config.huber_geometric;
    start.huber_photometric = config.huber_photometric;
    scales = measure_term_scales(ne.geometric_residuals, ne.photometric_residuals, scales.value_or(start),
                                 config.residual_scale);
  }

  /// `fixed` (a level's parameters) with the measured scales: Eq. (3) of residual_scale.hpp.
  static void apply_scales(const LinearizeParams& fixed, const TermScales& s, LinearizeParams& p) {
    p.huber_geometric = static_cast<float>(s.huber_geometric);
    p.huber_photometric = static_cast<float>(s.huber_photometric);
    p.weight_geometric = static_cast<float>(fixed.weight_geometric * s.geometric_factor);
    p.weight_photometric = static_cast<float>(fixed.weight_photometric * s.photometric_factor);
  }

  /// a = mean(I_m) / mean(I_f) over the last linearisation's photometric pairs (Huber-weighted); unchanged
  /// when they are too few or too dark.
  void update_gain(const BrightnessSums& s) {
    if (s.w < 50.0 || !(s.f > 1e-3 * s.w)) return;
    result.photometric_gain = std::clamp(s.m / s.f, 0.5, 2.0);  // the ratio of the means
  }

  /// Levels `from` down to 0, coarse to fine.
  LostReason run_levels(const std::vector<ModelLevel>& models, const FramePyramid& frame, int from) {
    for (int level = from; level >= 0; --level) {
      const LostReason reason = run_level(models[level], frame.levels[level], level);
      if (reason != LostReason::None) return reason;
    }
    if (would_lose_to_normal_gate()) return rerun_widened(models[0], frame.levels[0]);
    return LostReason::None;
  }

  /// A frame without depth or a non-finite guess fails before any solve.
  std::optional<LostReason> precheck(const FramePyramid& frame) const {
    if (frame.levels.front().num_valid() == 0) return LostReason::NoDepth;
    if (!is_finite(guess)) return LostReason::Diverged;
    return std::nullopt;
  }

  TrackingResult finish(LostReason reason) {
    fill_statistics(last, condition, result);
    if (reason == LostReason::None) reason = final_check(config, last, result);
    result.reason = reason;
    result.state = reason == LostReason::None ? TrackingState::Ok : TrackingState::Lost;
    return result;
  }
};

/// The start of wide_starts() whose coarsest-level solve (gate widened) then matches the most coarse pixels
/// at the normal gate; `guess` when none converges.
Pose best_coarse_start(const TrackerConfig& config, const std::vector<ModelLevel>& models,
                       const FramePyramid& frame, const Pose& guess, const WideSearchConfig& wide) {
  const int top = config.levels - 1;
  const LinearizeParams normal = level_params(config, top);
  LinearizeParams search = normal;
  search.max_distance *= static_cast<float>(wide.gate_factor);
  Pose best = guess;
  std::size_t best_inliers = 0;
  for (const Pose& start : wide_starts(guess, wide)) {
    Solve coarse{config, guess, {}, {}, 0.0, {}};
    coarse.result.T_model_camera = start;
    if (coarse.run_level(models[top], frame.levels[top], top, search) != LostReason::None) continue;
    const std::size_t inliers =
        linearize(models[top], frame.levels[top], coarse.result.T_model_camera, normal).inliers;
    if (inliers > best_inliers) {  // ties keep the earlier start: the guess first
      best_inliers = inliers;
      best = coarse.result.T_model_camera;
    }
  }
  return best;
}

/// track() and, with `wide`, track_wide(): the checks, the optional wide search, then every level coarse to
/// fine.
TrackingResult run_track(const TrackerConfig& config, const std::vector<ModelLevel>& models,
                         const FramePyramid& frame, const Pose& T_model_camera_guess,
                         const WideSearchConfig* wide) {
  check_frame(config, frame);
  Solve solve{config, start_pose(T_model_camera_guess), {}, {}, 0.0, {}};
  solve.result.T_model_camera = solve.guess;
  if (const auto failure = solve.precheck(frame)) return solve.finish(*failure);
  if (wide) solve.result.T_model_camera = best_coarse_start(config, models, frame, solve.guess, *wide);
  return solve.finish(solve.run_levels(models, frame, config.levels - 1));
}

}  // namespace

void TrackerConfig::validate() const {
  validate_fields("odometry tracker config", *this, [](auto& io, TrackerConfig& c) { visit_all(io, c); });
}

void WideSearchConfig::validate() const {
  validate_fields("odometry wide search config", *this);
}

std::string to_string(LostReason reason) {
  static constexpr NameTable<LostReason, 8> kNames{{{LostReason::None, "none"},
                                                    {LostReason::NoDepth, "no depth"},
                                                    {LostReason::TooFewInliers, "too few inliers"},
                                                    {LostReason::LargeResidual, "large residual"},
                                                    {LostReason::IllConditioned, "ill-conditioned"},
                                                    {LostReason::Diverged, "diverged"},
                                                    {LostReason::Unconfirmed, "unconfirmed"},
                                                    {LostReason::NotLocalised, "not localised"}}};
  return name_of(kNames, reason);
}

Tracker::Tracker(const TrackerConfig& config) : config_(config) {
  config_.validate();
}

PreparedModel Tracker::prepare(const SurfaceImage& model) const {
  validate_surface(model, "odometry model");
  PreparedModel prepared;
  prepared.levels_ = std::make_shared<const std::vector<ModelLevel>>(prepare_models(config_, model));
  prepared.with_intensity = config_.photometric_weight != 0.0;
  return prepared;
}

/// The prepared levels, checked against the tracker that uses them (a programmer's error otherwise).
const std::vector<ModelLevel>& Tracker::levels_of(const PreparedModel& model) const {
  assert(!model.empty() && model.levels_->size() == std::size_t(config_.levels) &&
         model.with_intensity == (config_.photometric_weight != 0.0));
  return *model.levels_;
}

TrackingResult Tracker::track(const SurfaceImage& model, const FramePyramid& frame,
                              const Pose& T_model_camera_guess) const {
  return track(prepare(model), frame, T_model_camera_guess);
}

TrackingResult Tracker::track(const PreparedModel& model, const FramePyramid& frame,
                              const Pose& T_model_camera_guess) const {
  return run_track(config_, levels_of(model), frame, T_model_camera_guess, nullptr);
}

TrackingResult Tracker::track_wide(const SurfaceImage& model, const FramePyramid& frame,
                                   const Pose& T_model_camera_guess, const WideSearchConfig& wide) const {
  return track_wide(prepare(model), frame, T_model_camera_guess, wide);
}

TrackingResult Tracker::track_wide(const PreparedModel& model, const FramePyramid& frame,
                                   const Pose& T_model_camera_guess, const WideSearchConfig& wide) const {
  wide.validate();
  return run_track(config_, levels_of(model), frame, T_model_camera_guess, &wide);
}

}  // namespace fdslam::odometry
