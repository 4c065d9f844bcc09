#pragma once
// One Gauss-Newton linearisation of the tracker's cost (tracker.hpp Eqs. 1-2) over one pyramid level:
// per-pixel association and residuals (kernels.hpp), reduced into 6x6 normal equations in parallel.
#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "fdslam/core/surface_image.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/odometry/normal_gate.hpp"
#include "fdslam/odometry/residual_scale.hpp"

namespace fdslam::odometry {

/// A model level ready for the photometric term: intensity masked to NaN where the model has no point, and
/// its central-difference gradients dI/du, dI/dv (1/px; NaN where a neighbour is missing).
struct ModelLevel {
  SurfaceImage surface;
  cv::Mat intensity;  ///< CV_32FC1, empty when the model has no intensity
  cv::Mat grad_u, grad_v;
};
ModelLevel prepare_model_level(const SurfaceImage& surface);

/// Per-level parameters of one linearisation (plain data).
struct LinearizeParams {
  float max_distance = 0.05f;  ///< m
  float min_normal_cos = 0.866f;
  float huber_geometric = 0.01f;  ///< m
  float huber_photometric = 0.05f;
  float weight_geometric = 1.0f;
  float weight_photometric = 0.1f;   ///< 0 or a model / frame without intensity: photometric term off
  float inverse_depth_power = 3.0f;  ///< geometric term: (1 m / z)^power
  float photometric_inverse_depth_power = 2.0f;
  /// The frame's intensity enters Eq. (2) as gain * I_f (its exposure against the model's).
  float gain = 1.0f;
  bool gain_sums = false;  ///< accumulate NormalEquations::brightness (for the next gain estimate)
  /// Per-depth-bin normal gate (kGateDepthBins cosines, normal_gate.hpp) instead of min_normal_cos; the
  /// array must outlive the call. nullptr: min_normal_cos everywhere.
  const float* min_normal_cos_by_depth = nullptr;
  bool normal_spread = false;        ///< accumulate NormalEquations::spread (for a widened gate)
  bool residual_histograms = false;  ///< accumulate NormalEquations::*_residuals (robust term scales)
  /// The row loop compiled for AVX2 where the CPU has it (core/cpu_features.hpp): the same results, bit for
  /// bit; false forces the plain loop (tests).
  bool simd = true;
};

/// Huber-weighted sums of the frame's raw and the model's intensities over the photometric residuals of one
/// linearisation: the next brightness gain is m / f.
struct BrightnessSums {
  double w = 0.0, f = 0.0, m = 0.0;
  void add(double weight, double i_f, double i_m) { w += weight, f += weight * i_f, m += weight * i_m; }
  void merge(const BrightnessSums& o) { w += o.w, f += o.f, m += o.m; }
};

/// Normal equations H xi = -g of the IRLS-weighted, normalised residuals, plus statistics. H is stored as
/// its upper triangle (21 values, row-major), summed in double over image rows (each row's sums in float,
/// internal/row_sums.hpp).
struct NormalEquations {
  std::array<double, 21> H{};
  std::array<double, 6> g{};
  double cost = 0.0;                  ///< weighted Huber cost, Eqs. (1) + (2)
  std::size_t valid = 0;              ///< frame pixels with a point and normal
  std::size_t inliers = 0;            ///< of those, associated within the gates
  std::size_t on_model = 0;           ///< of those, projected onto a model surface (inliers included)
  std::size_t photometric_count = 0;  ///< inliers that also had a photometric residual
  double sum_sq_geometric = 0.0;      ///< m^2, unweighted
  double sum_sq_photometric = 0.0;    ///< unweighted
  double sum_depth = 0.0;             ///< m, of the inliers' model-frame points
  BrightnessSums brightness;          ///< for the next gain estimate (LinearizeParams::gain_sums)
  NormalSpread spread;                ///< LinearizeParams::normal_spread: angles of the pairs within distance
  /// |r| of each term's residuals (range: the level's distance gate, 0.25 intensity), residual_scale.hpp
  ResidualHistogram geometric_residuals, photometric_residuals;

  void merge(const NormalEquations& other);
  Eigen::Matrix<double, 6, 6> hessian() const;
  Eigen::Matrix<double, 6, 1> gradient() const;
};

/// Linearises at T_model_camera: frame pixels (frame level) against the model level.
NormalEquations linearize(const ModelLevel& model, const SurfaceImage& frame, const Pose& T_model_camera,
                          const LinearizeParams& params);

}  // namespace fdslam::odometry
