#pragma once
// The association gate on normals, widened by depth where the measured normals disagree more.
//
// A frame normal is a difference of neighbouring depths, so its noise grows with the depth noise (Kinect-like
// sensors: sigma_z ~ z^2) and shrinks with the pixel footprint (~ z / f): far surfaces of a low-resolution or
// noisy sensor give normals that a fixed 20 deg gate mostly rejects, although the points lie on the model
// (docs/records/tracker.md: a room seen at 4-6 m matched 16 % of its on-model pixels). How noisy depends on the
// sensor (real Kinect depth is spatially correlated, the simulated noise is not), so the spread is measured,
// not modelled: the angles between R n_c and n_m of the pixels within the distance gate, binned by the frame
// point's depth, and each bin's gate widened to spread_factor times its median angle.
#include <array>
#include <cstdint>
#include <vector>

#include "fdslam/core/kernel_math.hpp"

namespace fdslam::odometry {

inline constexpr int kGateDepthBins = 32;      ///< depth bins of the gate table; the last holds all beyond
inline constexpr float kGateBinWidth = 0.25f;  ///< m per depth bin
inline constexpr int kGateAngleBins = 128;     ///< bins of sin(angle / 2) over [0, sin 45 deg]: 0-90 deg

/// The depth bin of a frame point at z-depth z (m).
FDSLAM_HD inline int gate_depth_bin(float z) {
  const int b = static_cast<int>(z * (1.0f / kGateBinWidth));
  return b < 0 ? 0 : (b >= kGateDepthBins ? kGateDepthBins - 1 : b);
}

/// Per-depth-bin histograms of the angle between matched normals (one linearisation).
struct NormalSpread {
  std::vector<std::uint32_t> counts;  ///< kGateDepthBins x kGateAngleBins, empty until the first add
  /// One pair at frame depth z with cos(angle) = normal_cos.
  void add(float z, float normal_cos);
  void merge(const NormalSpread& other);
};

/// Settings of the widened gate.
struct NormalGateConfig {
  double base_angle_deg = 20.0;  ///< no bin gates tighter than this (the fixed gate's angle)
  double max_angle_deg = 60.0;   ///< nor wider than this
  double spread_factor = 2.0;    ///< gate = this x the bin's median angle (~95 % of a Rayleigh spread)
  int min_samples = 100;         ///< bins with fewer pairs keep base_angle_deg
};

/// cos of each depth bin's gate angle: clamp(spread_factor * median angle, base, max).
std::array<float, kGateDepthBins> widened_normal_gate(const NormalSpread& spread, const NormalGateConfig& c);

}  // namespace fdslam::odometry
