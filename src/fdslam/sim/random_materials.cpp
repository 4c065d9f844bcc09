#include "fdslam/sim/random_materials.hpp"

namespace fdslam::sim {

Material textured(Draw& d) {
  Material m;
  m.colour_a = d.colour();
  m.colour_b = d.colour();
  m.frequency = float(d.uniform(1.5, 8.0));
  m.seed = d.seed();
  if (d.chance(0.6)) {
    m.stripe_colour = d.colour();
    m.stripe_direction =
        Vec3f(float(d.uniform(-1, 1)), float(d.uniform(-1, 1)), float(d.uniform(-1, 1))).normalized();
    m.stripe_frequency = float(d.uniform(1.0, 8.0));
    m.stripe_width = float(d.uniform(0.05, 0.3));
  }
  if (d.chance(0.6)) {
    m.blob_colour = d.colour();
    m.blob_frequency = float(d.uniform(1.5, 7.0));
    m.blob_threshold = float(d.uniform(0.66, 0.76));
  }
  return m;
}

Material textureless(Draw& d, const Vec3f& colour) {
  Material m;
  m.colour_a = colour;
  m.colour_b = colour * float(d.uniform(0.97, 1.03));
  m.frequency = float(d.uniform(1.0, 3.0));
  m.seed = d.seed();
  return m;
}

Material material(Draw& d, Texturing t) {
  const bool plain = t == Texturing::Textureless || (t == Texturing::Mixed && d.chance(0.5));
  return plain ? textureless(d, d.colour()) : textured(d);
}

}  // namespace fdslam::sim
