#include "fdslam/odometry/normal_gate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fdslam::odometry {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr float kSinHalf90 = 0.70710678f;  // sin(45 deg): the half angle of 90 deg

/// sin(angle / 2) = sqrt((1 - cos) / 2): monotone in the angle, one square root per pair instead of acos.
int angle_bin(float normal_cos) {
  const float s = std::sqrt(std::max(0.0f, 0.5f * (1.0f - normal_cos)));
  return std::min(kGateAngleBins - 1, static_cast<int>(s * (kGateAngleBins / kSinHalf90)));
}

/// The angle (deg) at the centre of an angle bin.
double bin_angle_deg(int bin) {
  const double s = (bin + 0.5) * (kSinHalf90 / kGateAngleBins);
  return 2.0 * std::asin(s) / kDegree;
}

}  // namespace

void NormalSpread::add(float z, float normal_cos) {
  if (counts.empty()) counts.assign(std::size_t(kGateDepthBins) * kGateAngleBins, 0);
  ++counts[std::size_t(gate_depth_bin(z)) * kGateAngleBins + std::size_t(angle_bin(normal_cos))];
}

void NormalSpread::merge(const NormalSpread& other) {
  if (other.counts.empty()) return;
  if (counts.empty()) {
    counts = other.counts;
    return;
  }
  for (std::size_t i = 0; i < counts.size(); ++i) counts[i] += other.counts[i];
}

std::array<float, kGateDepthBins> widened_normal_gate(const NormalSpread& spread, const NormalGateConfig& c) {
  std::array<float, kGateDepthBins> min_cos;
  min_cos.fill(static_cast<float>(std::cos(c.base_angle_deg * kDegree)));
  if (spread.counts.empty()) return min_cos;
  for (int d = 0; d < kGateDepthBins; ++d) {
    const std::uint32_t* h = spread.counts.data() + std::size_t(d) * kGateAngleBins;
    std::uint64_t n = 0;
    for (int a = 0; a < kGateAngleBins; ++a) n += h[a];
    if (n < std::uint64_t(std::max(1, c.min_samples))) continue;
    std::uint64_t below = 0;
    int median = 0;
    while (median < kGateAngleBins - 1 && 2 * (below + h[median]) < n) below += h[median++];
    const double angle =
        std::clamp(c.spread_factor * bin_angle_deg(median), c.base_angle_deg, c.max_angle_deg);
    min_cos[std::size_t(d)] = static_cast<float>(std::cos(angle * kDegree));
  }
  return min_cos;
}

}  // namespace fdslam::odometry
