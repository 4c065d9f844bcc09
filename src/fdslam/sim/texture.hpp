#pragma once
// Procedural, non-repeating surface texture: colour is a function of the 3-D surface point only, so every
// view of a point sees the same albedo. Multi-octave value noise on a hashed integer lattice (no period)
// gives smooth variation for photometric terms; warped stripes and thresholded blobs give sharp, irregular
// edges and corners for feature detectors.
#include <cstdint>

#include "fdslam/core/types.hpp"

namespace fdslam::sim {

/// Surface appearance parameters. Colours are linear RGB in [0, 1].
struct Material {
  Vec3f colour_a = Vec3f(0.6f, 0.6f, 0.6f);  ///< base colour where the fBm noise is 0
  Vec3f colour_b = Vec3f(0.3f, 0.3f, 0.3f);  ///< base colour where the fBm noise is 1
  float frequency = 3.0f;                    ///< lowest fBm octave (1/m)
  int octaves = 5;                           ///< fBm octaves, each at twice the frequency, half the weight
  Vec3f stripe_colour = Vec3f(0.1f, 0.1f, 0.1f);
  Vec3f stripe_direction = Vec3f::UnitX();  ///< stripes run across this world direction
  float stripe_frequency = 0.0f;            ///< stripes per metre; 0 = none
  float stripe_width = 0.25f;               ///< painted fraction of each stripe period
  float stripe_warp = 0.8f;                 ///< stripe phase shift per unit of fBm noise (periods)
  Vec3f blob_colour = Vec3f(0.9f, 0.9f, 0.9f);
  float blob_frequency = 0.0f;   ///< blob noise frequency (1/m); 0 = none
  float blob_threshold = 0.72f;  ///< value-noise level in [0, 1] above which blobs are painted
  std::uint32_t seed = 0;        ///< decorrelates the noise lattice between surfaces
  /// The texture is painted at p - origin (m): equal materials with origins a shift apart paint
  /// shifted copies (identical rooms).
  Vec3 origin = Vec3::Zero();
};

/// Smooth value noise in [0, 1] at p (lattice spacing 1), quintic interpolation.
float value_noise(const Vec3& p, std::uint32_t seed);
/// Fractal sum of `octaves` value-noise octaves in [0, 1]; frequency doubles (x2.03, to avoid lattice
/// alignment) and weight halves per octave.
float fbm(const Vec3& p, int octaves, std::uint32_t seed);
/// Albedo (linear RGB in [0, 1]) of the material at world point p (m).
Vec3f albedo(const Material& material, const Vec3& p);

}  // namespace fdslam::sim
