#pragma once
// Photometric effects of a real RGB-D camera on its colour images: auto-exposure and white balance that
// drift while the camera moves, and vignetting. The same surface then changes intensity from frame to frame,
// which a photometric tracker must model. Deterministic for (seed, time).
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "fdslam/core/types.hpp"

namespace fdslam::sim {

struct CameraEffects {
  /// Amplitude of the log exposure gain: gain(t) = exp(exposure_amplitude * s(t)), s a smooth curve in
  /// [-1, 1] drawn from the seed (0.3: the gain wanders between 0.74 and 1.35).
  double exposure_amplitude = 0.0;
  double exposure_period = 3.0;  ///< s; the slowest period of s(t)
  /// Amplitude of each channel's log gain around the common one (white balance).
  double white_balance_amplitude = 0.0;
  /// Brightness falls as 1 - vignetting * (r / r_corner)^2 with the distance r from the image centre.
  double vignetting = 0.0;

  bool any() const {
    return exposure_amplitude != 0.0 || white_balance_amplitude != 0.0 || vignetting != 0.0;
  }
  /// The effects of `fdslam synth --camera-effects on`: exposure 0.3, white balance 0.05, vignetting 0.3.
  static CameraEffects typical();
  /// Throws InputError naming the field for values that cannot work (negative amplitudes, vignetting
  /// outside [0, 1), a non-positive period).
  void validate(const std::string& what) const;
};

/// Per-channel (R, G, B) gain at time t (s) of a sequence with `seed`.
Vec3 channel_gains(const CameraEffects& effects, std::uint64_t seed, double t);

/// Applies the gains at time t and the vignetting to an 8-bit RGB image in place (saturating at 255).
void apply_camera_effects(cv::Mat& colour, const CameraEffects& effects, std::uint64_t seed, double t);

}  // namespace fdslam::sim
