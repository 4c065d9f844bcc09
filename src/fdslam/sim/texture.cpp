#include "fdslam/sim/texture.hpp"

#include <algorithm>
#include <cmath>

namespace fdslam::sim {
namespace {

// Lattice point hash: a spatial hash (x * P1 ^ y * P2 ^ z * P3 ^ seed) through a murmur3-style finaliser, to
// [0, 1).
std::uint32_t lattice_x(std::int64_t x) {
  return static_cast<std::uint32_t>(x) * 73856093u;
}
std::uint32_t lattice_y(std::int64_t y) {
  return static_cast<std::uint32_t>(y) * 19349663u;
}
std::uint32_t lattice_z(std::int64_t z, std::uint32_t seed) {
  return static_cast<std::uint32_t>(z) * 83492791u ^ seed * 0x9E3779B9u;
}
float finalise(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

/// floor() as an integer, without the libm call.
std::int64_t floor_to_int(double x) {
  const auto i = static_cast<std::int64_t>(x);
  return x < static_cast<double>(i) ? i - 1 : i;
}

float fade(float t) {
  return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f);
}
float lerp(float a, float b, float t) {
  return a + (b - a) * t;
}
Vec3f mix(const Vec3f& a, const Vec3f& b, float t) {
  return a + (b - a) * t;
}

}  // namespace

float value_noise(const Vec3& p, std::uint32_t seed) {
  const std::int64_t x = floor_to_int(p.x()), y = floor_to_int(p.y()), z = floor_to_int(p.z());
  const float u = fade(static_cast<float>(p.x() - static_cast<double>(x)));
  const float v = fade(static_cast<float>(p.y() - static_cast<double>(y)));
  const float w = fade(static_cast<float>(p.z() - static_cast<double>(z)));
  const std::uint32_t hx[2] = {lattice_x(x), lattice_x(x + 1)};
  const std::uint32_t hy[2] = {lattice_y(y), lattice_y(y + 1)};
  const std::uint32_t hz[2] = {lattice_z(z, seed), lattice_z(z + 1, seed)};
  float c[2][2];
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k)
      c[j][k] = lerp(finalise(hx[0] ^ hy[j] ^ hz[k]), finalise(hx[1] ^ hy[j] ^ hz[k]), u);
  return lerp(lerp(c[0][0], c[1][0], v), lerp(c[0][1], c[1][1], v), w);
}

float fbm(const Vec3& p, int octaves, std::uint32_t seed) {
  float sum = 0.0f, weight = 1.0f, total = 0.0f;
  double scale = 1.0;
  for (int i = 0; i < octaves; ++i) {
    sum += weight * value_noise(p * scale, seed + 7919u * static_cast<std::uint32_t>(i));
    total += weight;
    weight *= 0.5f;
    scale *= 2.03;
  }
  return total > 0.0f ? sum / total : 0.0f;
}

Vec3f albedo(const Material& m, const Vec3& p_world) {
  const Vec3 p = p_world - m.origin;
  const float n = fbm(p * m.frequency, m.octaves, m.seed);
  // Stretch the fBm's narrow central distribution so the palette is used fully.
  const float contrast = std::clamp(0.5f + 1.8f * (n - 0.5f), 0.0f, 1.0f);
  Vec3f colour = mix(m.colour_a, m.colour_b, contrast);
  if (m.stripe_frequency > 0.0f) {
    const double phase = m.stripe_frequency * p.dot(m.stripe_direction.cast<double>()) + m.stripe_warp * n;
    if (phase - std::floor(phase) < m.stripe_width) colour = mix(colour, m.stripe_colour, 0.75f);
  }
  if (m.blob_frequency > 0.0f && value_noise(p * m.blob_frequency, m.seed ^ 0xB10Bu) > m.blob_threshold)
    colour = mix(colour, m.blob_colour, 0.8f);
  return colour;
}

}  // namespace fdslam::sim
