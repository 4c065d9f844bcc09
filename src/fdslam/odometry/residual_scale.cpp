#include "fdslam/odometry/residual_scale.hpp"

#include <algorithm>

namespace fdslam::odometry {
namespace {

constexpr double kMadToSigma = 1.4826;  // 1 / Phi^-1(3/4): median |r| of a unit Gaussian

}  // namespace

void ResidualHistogram::merge(const ResidualHistogram& other) {
  if (counts.empty())
    counts = other.counts;
  else if (!other.counts.empty())
    for (std::size_t b = 0; b < counts.size(); ++b) counts[b] += other.counts[b];
  total += other.total;
  sum_depth_weight += other.sum_depth_weight;
}

double ResidualHistogram::median() const {
  if (total == 0) return 0.0;
  const double half = 0.5 * static_cast<double>(total), width = static_cast<double>(range) / kBins;
  double below = 0.0;
  for (int b = 0; b < kBins; ++b) {
    const double n = counts[static_cast<std::size_t>(b)];
    if (below + n >= half) return (b + (n > 0.0 ? (half - below) / n : 0.0)) * width;
    below += n;
  }
  return static_cast<double>(range);
}

TermScales measure_term_scales(const ResidualHistogram& geometric, const ResidualHistogram& photometric,
                               const TermScales& previous, const ResidualScaleConfig& c) {
  TermScales s = previous;
  if (geometric.total >= c.min_samples) {
    s.huber_geometric = std::max(c.min_geometric, c.huber_k * kMadToSigma * geometric.median());
    s.geometric_factor = 1.0 / std::max(1e-6, geometric.mean_depth_weight());
  }
  if (photometric.total >= c.min_samples) {
    s.huber_photometric = std::max(c.min_photometric, c.huber_k * kMadToSigma * photometric.median());
    s.photometric_factor = 1.0 / std::max(1e-6, photometric.mean_depth_weight());
  }
  return s;
}

}  // namespace fdslam::odometry
