#pragma once
// Seeded draws and random materials, shared by the random rooms and the building (same seed, same scene on
// any platform: draws come from std::mt19937_64 bits, whose output the standard fixes).
#include <cstdint>
#include <random>

#include "fdslam/sim/synth_config.hpp"
#include "fdslam/sim/texture.hpp"

namespace fdslam::sim {

/// Uniform draws from std::mt19937_64's bits (its output is fixed by the standard; the distributions are
/// not).
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double a, double b) { return a + (b - a) * double(rng_() >> 11) * 0x1.0p-53; }
  int integer(int a, int b) { return a + int(uniform(0.0, double(b - a + 1) - 1e-9)); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  Vec3f colour() {
    return Vec3f(float(uniform(0.1, 0.95)), float(uniform(0.1, 0.95)), float(uniform(0.1, 0.95)));
  }
  std::uint32_t seed() { return static_cast<std::uint32_t>(rng_() >> 32); }

 private:
  std::mt19937_64 rng_;
};

/// Value noise with, at random, stripes and blobs.
Material textured(Draw& d);
/// One colour, its noise at most 3 % brighter or darker: too little for corners or photometric gradients.
Material textureless(Draw& d, const Vec3f& colour);
/// textured or textureless as `t` says (Mixed: either, half and half).
Material material(Draw& d, Texturing t);

}  // namespace fdslam::sim
