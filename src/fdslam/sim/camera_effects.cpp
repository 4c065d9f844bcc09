#include "fdslam/sim/camera_effects.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fdslam/sim/noise_model.hpp"
#include "fdslam/sim/synth_fields.hpp"

namespace fdslam::sim {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// A smooth curve in [-1, 1]: two sinusoids (periods P and 0.37 P) with phases drawn from (seed, stream).
double wander(std::uint64_t seed, std::uint32_t stream, double t, double period) {
  const std::uint64_t key = pixel_key(seed, 0x5eed0000ull + stream);
  const double phase1 = kTwoPi * uniform01(key, 0), phase2 = kTwoPi * uniform01(key, 1);
  return (std::sin(kTwoPi * t / period + phase1) + 0.5 * std::sin(kTwoPi * t / (0.37 * period) + phase2)) /
         1.5;
}

}  // namespace

CameraEffects CameraEffects::typical() {
  CameraEffects e;
  e.exposure_amplitude = 0.3;
  e.white_balance_amplitude = 0.05;
  e.vignetting = 0.3;
  return e;
}

void CameraEffects::validate(const std::string& what) const {
  validate_fields(what, *this);
}

Vec3 channel_gains(const CameraEffects& e, std::uint64_t seed, double t) {
  const double common = e.exposure_amplitude * wander(seed, 0, t, e.exposure_period);
  Vec3 g;
  for (int c = 0; c < 3; ++c)
    g[c] = std::exp(common + e.white_balance_amplitude * wander(seed, 1 + c, t, 1.7 * e.exposure_period));
  return g;
}

void apply_camera_effects(cv::Mat& colour, const CameraEffects& e, std::uint64_t seed, double t) {
  CV_Assert(colour.type() == CV_8UC3);
  if (!e.any()) return;
  const Vec3 g = channel_gains(e, seed, t);
  const double cx = 0.5 * (colour.cols - 1), cy = 0.5 * (colour.rows - 1);
  const double inv_r2_corner = 1.0 / (cx * cx + cy * cy);
  for (int v = 0; v < colour.rows; ++v) {
    auto* row = colour.ptr<cv::Vec3b>(v);
    for (int u = 0; u < colour.cols; ++u) {
      const double r2 = ((u - cx) * (u - cx) + (v - cy) * (v - cy)) * inv_r2_corner;
      const double fall = 1.0 - e.vignetting * r2;
      for (int c = 0; c < 3; ++c)
        row[u][c] = static_cast<unsigned char>(std::clamp(std::lround(row[u][c] * g[c] * fall), 0L, 255L));
    }
  }
}

}  // namespace fdslam::sim
