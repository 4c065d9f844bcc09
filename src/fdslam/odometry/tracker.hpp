#pragma once
// Dense frame-to-model RGB-D tracking (KinectFusion's ICP, Newcombe et al. ISMAR 2011, plus the photometric
// term of ElasticFusion, Whelan et al. RSS 2015 / IJRR 2016, and DVO, Kerl et al. ICRA 2013): coarse-to-fine
// Gauss-Newton on se(3) minimising, over the frame's pixels c that find a model pixel by projective data
// association,
//
//   E(T) = w_geo * sum_c  w_z(c) rho( n_m . (T p_c - q_m) / huber_geometric )                       (1)
//        + w_rgb * sum_c  w_z(c) rho( (I_m(pi(T p_c)) - I_f(c)) / huber_photometric )               (2)
//
// rho the Huber loss (threshold 1 on the normalised residual, solved by IRLS), w_z(c) = (1 m / z_c)^power the
// inverse-depth weight of the frame point. Dividing each residual by its Huber threshold makes both terms
// dimensionless, so w_geo / w_rgb is a plain relative weight. (2) uses the gradient of the MODEL intensity at
// the projected sub-pixel: the exact derivative of the residual we evaluate (data association runs from frame
// pixels into the model, so the model image is the warped one; ElasticFusion instead warps model points into
// the frame and uses the frame's gradients, the same choice seen from the other side). Model gradients are
// computed once per track() call and level, so the cost per iteration is a bilinear lookup.
//
// Frames: the model's points / normals are in the model camera frame (the map ray-casts at T_submap_model);
// T_model_camera maps the current frame's camera points into that frame. Update: left-multiplicative,
// T <- exp(xi) T with xi = (upsilon, omega) in the model camera frame (kernels.hpp, motion.hpp).
#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdslam/core/surface_image.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/odometry/residual_scale.hpp"

namespace fdslam::odometry {

inline constexpr int kMaxLevels = 4;

struct TrackerConfig {
  int levels = 3;  ///< pyramid levels used (1..kMaxLevels); the frame pyramid must have at least as many
  /// Gauss-Newton iterations per level, FINEST FIRST (index 0 = level 0 = model resolution), as in
  /// KinectFusion / ElasticFusion ({10, 5, 4}); levels run coarsest first. A level stops early once the
  /// update is below the convergence thresholds.
  std::array<int, kMaxLevels> iterations{10, 5, 4, 4};
  double geometric_weight = 1.0;  ///< w_geo of Eq. (1); 0 = photometric only
  /// w_rgb of Eq. (2); 0 = geometric only (ICP). Colour must be registered to depth (see the app's run).
  /// Measurements: docs/records/tracker.md.
  double photometric_weight = 2.0;
  /// Level l weighs Eq. (2) by photometric_weight * factor^l: the photometric basin is narrower than the
  /// geometric one, and at full weight on the coarse levels it locks a 5 cm / 3 deg start into a wrong
  /// minimum (tracker test); the coarse levels bring the geometry in, the fine ones add the colour.
  double photometric_level_factor = 0.25;
  double huber_geometric = 0.01;    ///< m; Huber threshold and scale of the point-to-plane residual
  double huber_photometric = 0.05;  ///< intensity units ([0, 1]); Huber threshold and scale of Eq. (2)
  /// Exponent of the inverse-depth weight (1 m / z)^power of the geometric term in the normal equations.
  /// Kinect noise grows as z^2 (std), so maximum likelihood would be power 4, but 4 lets the nearest ~20 %
  /// of the points dominate and loses the far structure that constrains rotation (docs/records/tracker.md).
  double inverse_depth_power = 3.0;
  /// The same for the photometric term (its residual's sensitivity to depth error also grows with z).
  double photometric_inverse_depth_power = 2.0;
  /// Model the frame's exposure against the model's: Eq. (2) compares I_m with a I_f, the gain a (in
  /// [0.5, 2]) re-estimated after every linearisation as the ratio of the Huber-weighted means of I_m and
  /// I_f over the photometric pairs (alternating with the pose). The pipeline then fuses the frame's colour
  /// times the gain, so that the model keeps one exposure. Off by default; the variants tried and what
  /// they measured: docs/records/camera.md.
  bool photometric_affine = false;
  /// Normalise each term by its own residual spread, re-measured every linearisation (residual_scale.hpp
  /// Eq. 3): the Huber thresholds become residual_scale.huber_k sigmas and each term is divided by its mean
  /// depth weight, so photometric_weight / geometric_weight weighs a residual against a residual; the
  /// fixed huber_geometric / huber_photometric then only start the coarsest level. Measured: docs/records/tracker.md.
  bool robust_term_scales = false;
  ResidualScaleConfig residual_scale;  ///< used with robust_term_scales
  /// m; association gate on |T p_c - q_m| at level 0; level l allows this * coarse_distance_factor^l
  /// (coarse levels start farther from the optimum).
  double max_correspondence_distance = 0.05;
  double coarse_distance_factor = 1.5;
  /// Gate on the angle between R n_c and n_m at level 0. 20 deg against 30: it drops more associations
  /// across depth edges and between neighbouring surfaces (docs/records/tracker.md).
  double max_normal_angle_deg = 20.0;
  /// Level l gates at max_normal_angle_deg * this^l (at most 89 deg): coarse levels start farther from the
  /// optimum, where the normals of true matches still disagree (cf. coarse_distance_factor).
  double coarse_normal_angle_factor = 1.5;
  /// A frame that level 0 leaves below min_inlier_fraction is solved at level 0 again from there, normals
  /// gated per depth bin at normal_spread_factor x the median angle between the matched normals there,
  /// between max_normal_angle_deg and max_widened_normal_angle_deg (normal_gate.hpp): far, noisy depth then
  /// still counts, while every frame the fixed gate tracks keeps it (docs/records/tracker.md).
  bool widen_normal_gate = true;
  double normal_spread_factor = 2.0;
  double max_widened_normal_angle_deg = 60.0;

  /// A level stops when |upsilon| (m) and |omega| (rad) are below these (docs/records/tracker.md).
  double convergence_translation = 3e-4;
  double convergence_rotation = 3e-4;

  // Failure detection (checked on the final, level-0 system unless noted).
  std::size_t min_inliers = 100;  ///< absolute, at level 0 (level l: / 4^l, at least 12; every iteration)
  /// Inliers / valid frame pixels at level 0 (docs/records/tracker.md); the residual, conditioning and divergence
  /// checks still apply.
  double min_inlier_fraction = 0.1;
  double max_geometric_rmse = 0.03;   ///< m, over the inliers
  double max_photometric_rmse = 0.3;  ///< intensity units, over the photometric inliers (when used)
  /// Largest condition number of the normal equations, every iteration, after scaling the rotation block by
  /// the inliers' mean depth (so a radian and a metre of motion move points about equally); larger means a
  /// direction of motion is unobservable (e.g. a flat wall for ICP).
  double max_condition_number = 1e5;
  double max_translation_from_guess = 0.3;  ///< m; a larger total correction counts as divergence
  double max_rotation_from_guess_deg = 30.0;

  /// Throws InputError for values that cannot work (levels out of range, negative weights, both weights 0,
  /// non-positive scales or iterations).
  void validate() const;
};

/// A wider search of the coarsest level for a guess that may be far off (a fast camera): the coarsest level
/// is solved from the guess and from starts moved by +-k steps along each of the six axes of the camera
/// frame (k = 1..rings; a rotation turns the camera about its own centre), with the association gate widened
/// by gate_factor; the start whose pose then matches the most coarse pixels at the normal gate goes on
/// through every level. 1 + 12 * rings coarse solves (80x60 pixels at the default 320x240 model).
struct WideSearchConfig {
  /// Used by the pipeline's check of a fast or failed frame. Off by default: what it measured with and
  /// without the ORB check is in docs/records/relocalisation.md, section 1.
  bool enabled = false;
  double translation_step = 0.05;  ///< m
  double rotation_step_deg = 4.0;  ///< degrees
  int rings = 2;                   ///< starts at 1..rings steps on each side of the guess, per axis
  double gate_factor = 2.0;        ///< the coarsest level's association gate during the search, x this

  /// Throws InputError naming the field for values that cannot work.
  void validate() const;
};

enum class TrackingState { Ok, Lost };

enum class LostReason {
  None,            ///< state Ok
  NoDepth,         ///< the frame has no valid depth
  TooFewInliers,   ///< too few frame pixels matched the model (absolute or fraction)
  LargeResidual,   ///< geometric or photometric RMSE over the inliers above the limit
  IllConditioned,  ///< the normal equations do not constrain all six degrees of freedom
  Diverged,        ///< non-finite update, or a correction beyond the limits from the guess
  /// Set by the pipeline, not the tracker: a fast or large correction that neither the ORB features nor
  /// the overlap with the model confirm (a kidnapped camera the tracker locked onto the wrong surface).
  Unconfirmed,
  /// Set by the pipeline: localising in a saved map, the frame was neither tracked nor relocalised.
  NotLocalised,
};

std::string to_string(LostReason reason);

struct TrackingResult {
  Pose T_model_camera = Pose::Identity();  ///< estimate (when Lost: the last iterate, do not use)
  TrackingState state = TrackingState::Lost;
  LostReason reason = LostReason::None;
  std::size_t inliers = 0;       ///< level-0 frame pixels that passed association (last linearisation)
  double inlier_fraction = 0.0;  ///< inliers / valid level-0 frame pixels
  /// inliers / the valid level-0 frame pixels that project onto a model surface: how well the frame agrees
  /// with the model where the two overlap (a partial overlap keeps it high, a wrong alignment does not)
  double overlap_agreement = 0.0;
  double geometric_rmse = 0.0;       ///< m, point-to-plane, over the inliers (unweighted)
  double photometric_rmse = 0.0;     ///< intensity units, over the photometric inliers (unweighted)
  double condition_number = 0.0;     ///< of the depth-scaled normal equations (see max_condition_number)
  double photometric_gain = 1.0;     ///< a of TrackerConfig::photometric_affine (1 without it)
  int iterations = 0;                ///< Gauss-Newton iterations, all levels
  bool widened_normal_gate = false;  ///< level 0 was solved again with TrackerConfig::widen_normal_gate
  /// J^T W J of the last level-0 linearisation, xi = (upsilon, omega) in the model frame, residuals
  /// normalised by their Huber scales: an approximate information matrix of the pose (left perturbation).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();

  bool ok() const { return state == TrackingState::Ok; }
};

struct ModelLevel;  // linearize.hpp

/// A model image with its pyramid and intensity gradients, built by Tracker::prepare for that tracker's
/// levels and terms: prepared once, it serves every track() against the same image (the pipeline tracks
/// several frames against one ray-cast). Immutable and cheap to copy (shared); it keeps the image's buffers
/// alive, so writing into those buffers afterwards (a ray-cast into the same SurfaceImage) changes what it
/// tracks against: prepare it again then. Empty when default-constructed.
class PreparedModel {
 public:
  bool empty() const { return levels_ == nullptr; }

 private:
  friend class Tracker;
  std::shared_ptr<const std::vector<ModelLevel>> levels_;  ///< one per TrackerConfig::levels, finest first
  bool with_intensity = true;  ///< false: prepared without the photometric term (no intensity pyramid)
};

class Tracker {
 public:
  explicit Tracker(const TrackerConfig& config = {});  ///< validates the config
  /// Aligns `frame` (build_pyramid, >= config.levels levels) to `model` (e.g. the TSDF ray-cast, any size;
  /// fastest when frame level 0 has the model's size) starting from `T_model_camera_guess`.
  /// Never throws for a hard frame: failures are reported in the result's state. Throws InputError for a
  /// malformed model or a frame pyramid with too few levels. Thread-safe (const, no shared state).
  TrackingResult track(const SurfaceImage& model, const FramePyramid& frame,
                       const Pose& T_model_camera_guess) const;
  /// `model`'s pyramid and gradients for this tracker's track() calls. Throws InputError for a malformed
  /// model. track(model, ...) is track(prepare(model), ...).
  PreparedModel prepare(const SurfaceImage& model) const;
  /// track() against a model prepared by this tracker (or one with the same levels and terms), with the
  /// same result as against its image.
  TrackingResult track(const PreparedModel& model, const FramePyramid& frame,
                       const Pose& T_model_camera_guess) const;
  /// track() after the wider search of the coarsest level (WideSearchConfig). Same contract; the
  /// divergence limits still count from `T_model_camera_guess`. Deterministic.
  TrackingResult track_wide(const SurfaceImage& model, const FramePyramid& frame,
                            const Pose& T_model_camera_guess, const WideSearchConfig& wide) const;
  TrackingResult track_wide(const PreparedModel& model, const FramePyramid& frame,
                            const Pose& T_model_camera_guess, const WideSearchConfig& wide) const;
  const TrackerConfig& config() const { return config_; }

 private:
  const std::vector<ModelLevel>& levels_of(const PreparedModel& model) const;

  TrackerConfig config_;
};

}  // namespace fdslam::odometry
