#pragma once
// A robust scale of each term's residuals, measured every linearisation: the tracker can then
// normalise the geometric and the photometric term each by its own residual spread instead of fixed,
// per-data-set scales and a tuned relative weight.
//
// For a term with residuals r_i and inverse-depth weights w_i (tracker.hpp), the scale is
//   sigma = 1.4826 * median |r_i|                                                              (3)
// (the MAD about zero: a Gaussian's standard deviation, unmoved by up to half outliers), its Huber threshold
// is huber_k * sigma, and the term is weighted by 1 / mean(w_i), so that with both terms scaled this way
// each residual enters with weight ~ 1 / sigma^2 and w_geo / w_rgb compares residuals, not depth powers.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fdslam::odometry {

/// Histogram of |r| of one term over [0, range) (larger values fall in the last bin), mergeable across
/// threads. The median is exact to one bin (range / kBins), interpolated within it. The bins are allocated
/// on the first add (as NormalSpread's), so that a linearisation that keeps no histogram copies none.
struct ResidualHistogram {
  static constexpr int kBins = 128;
  float range = 1.0f;                 ///< set before the first add; merged histograms must share it
  std::vector<std::uint32_t> counts;  ///< kBins, empty until the first add
  std::size_t total = 0;
  double sum_depth_weight = 0.0;  ///< sum of the w_i of the residuals added

  void add(float abs_r, float depth_weight) {
    if (counts.empty()) counts.assign(kBins, 0);
    const int b = static_cast<int>(abs_r * (kBins / range));
    ++counts[static_cast<std::size_t>(b < 0 ? 0 : (b >= kBins ? kBins - 1 : b))];
    ++total;
    sum_depth_weight += depth_weight;
  }
  void merge(const ResidualHistogram& other);
  double median() const;  ///< median |r|; 0 when empty
  double mean_depth_weight() const { return total ? sum_depth_weight / static_cast<double>(total) : 0.0; }
};

/// Settings of Eq. (3).
struct ResidualScaleConfig {
  double huber_k = 1.345;          ///< Huber threshold in sigmas (95 % efficiency for Gaussian residuals)
  double min_geometric = 0.001;    ///< m; floor of the geometric threshold (noise-free data)
  double min_photometric = 0.004;  ///< intensity units (~1/255); floor of the photometric threshold
  std::size_t min_samples = 50;    ///< a term with fewer residuals keeps its previous scale
};

/// Huber thresholds and term weight factors of one linearisation.
struct TermScales {
  double huber_geometric = 0.01;    ///< m
  double huber_photometric = 0.05;  ///< intensity units
  double geometric_factor = 1.0;    ///< multiplies w_geo: 1 / mean depth weight
  double photometric_factor = 1.0;  ///< multiplies w_rgb
};

/// The scales measured from one linearisation's histograms; a term with too few residuals keeps `previous`.
TermScales measure_term_scales(const ResidualHistogram& geometric, const ResidualHistogram& photometric,
                               const TermScales& previous, const ResidualScaleConfig& c);

}  // namespace fdslam::odometry
