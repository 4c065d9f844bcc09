#pragma once
// Small scenes and cameras shared by the sim tests.
#include "fdslam/core/camera.hpp"
#include "fdslam/sim/scene.hpp"

namespace fdslam::sim::testing {

/// A material without texture features (plain noise), for geometry tests.
inline Material plain_material() {
  Material m;
  m.octaves = 2;
  return m;
}

/// The default room with plain walls and no objects.
inline Scene empty_room() {
  std::array<Material, 6> walls;
  walls.fill(plain_material());
  return Scene(Room{}, walls);
}

/// A small camera whose principal point is exactly the centre pixel (cx, cy integer).
inline PinholeCamera odd_camera() {
  PinholeCamera c;
  c.width = 161;
  c.height = 121;
  c.fx = c.fy = 130.0;
  c.cx = 80.0;
  c.cy = 60.0;
  return c;
}

/// The synthetic camera (525 px at 640x480) at an eighth of its size, 80x60: quick renders of whole views.
inline PinholeCamera eighth_camera() {
  PinholeCamera c;
  c.width = 80;
  c.height = 60;
  c.fx = c.fy = 525.0 / 8;
  c.cx = 39.5;
  c.cy = 29.5;
  return c;
}

}  // namespace fdslam::sim::testing
