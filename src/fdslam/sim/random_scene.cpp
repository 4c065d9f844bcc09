#include "fdslam/sim/random_scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "fdslam/core/name_table.hpp"
#include "fdslam/sim/random_materials.hpp"
#include "fdslam/sim/scene.hpp"
#include "fdslam/sim/synth_fields.hpp"

namespace fdslam::sim {

namespace {

constexpr double kPi = std::numbers::pi;

/// Footprints in the floor plane, as circles, so that objects do not intersect.
struct Footprint {
  Vec2 centre;
  double radius;
};

bool overlaps(const std::vector<Footprint>& placed, const Footprint& f) {
  return std::any_of(placed.begin(), placed.end(),
                     [&](const Footprint& p) { return (p.centre - f.centre).norm() < p.radius + f.radius; });
}

/// A point `inset` metres in from wall w (0..3: -x, +x, -y, +y) at fraction u along it, and the wall's
/// direction (unit, along the wall).
Vec2 along_wall(const Room& room, int w, double u, double inset, Vec2* direction) {
  const Vec2 lo = room.min.head<2>(), hi = room.max.head<2>();
  if (w < 2) {
    *direction = Vec2::UnitY();
    return {w == 0 ? lo.x() + inset : hi.x() - inset, lo.y() + u * (hi.y() - lo.y())};
  }
  *direction = Vec2::UnitX();
  return {lo.x() + u * (hi.x() - lo.x()), w == 2 ? lo.y() + inset : hi.y() - inset};
}

/// Geometry and appearance draw from two streams, so that a seed gives the same layout whatever the
/// texturing.
struct Draws {
  Draw shape;
  Draw paint;
};

/// A box or cylinder against a random wall, inside the wall band; skipped when it would overlap another.
void add_wall_object(Scene& s, Draws& r, const RandomSceneConfig& c, Texturing t,
                     std::vector<Footprint>& placed) {
  Draw& d = r.shape;
  const int wall = d.integer(0, 3);
  const double depth = d.uniform(0.2, c.wall_band);  // extent away from the wall
  const double width = d.uniform(0.3, 1.2);          // extent along it
  const double height = d.uniform(0.3, std::min(2.0, s.room().max.z() - 0.3));
  Vec2 dir;
  const Vec2 centre = along_wall(s.room(), wall, d.uniform(0.15, 0.85), 0.5 * depth + 0.01, &dir);
  const bool cylinder = d.chance(0.3);
  const double radius = cylinder ? 0.5 * depth : 0.5 * std::hypot(depth, width);
  const Footprint f{centre, radius};
  if (overlaps(placed, f)) return;
  placed.push_back(f);
  if (cylinder) {
    s.add(VerticalCylinder{centre, 0.5 * depth, 0.0, height}, material(r.paint, t));
    return;
  }
  const double yaw = std::atan2(dir.y(), dir.x());  // the box's x along the wall; it stays flush with it
  s.add(make_yawed_box({centre.x(), centre.y(), 0.5 * height}, {0.5 * width, 0.5 * depth, 0.5 * height}, yaw),
        material(r.paint, t));
}

/// 3-4 identical boxes along one wall, evenly spaced over its middle 60 % (>= 0.75 m apart in a 5 m room,
/// more than their footprints' 0.71 m), each in its own colour: textured in textured scenes, plain otherwise.
void add_repeated_row(Scene& s, Draws& r, const RandomSceneConfig& c, Texturing t,
                      std::vector<Footprint>& placed) {
  Draw& d = r.shape;
  const int wall = d.integer(0, 3), n = d.integer(3, 4);
  const double depth = d.uniform(0.25, std::min(0.5, c.wall_band)), width = d.uniform(0.25, 0.5);
  const double height = d.uniform(0.4, 1.2);
  Vec2 dir;
  for (int i = 0; i < n; ++i) {
    const double u = 0.2 + 0.6 * (i + 0.5) / n;
    const Vec2 centre = along_wall(s.room(), wall, u, 0.5 * depth + 0.01, &dir);
    const Footprint f{centre, 0.5 * std::hypot(depth, width)};
    if (overlaps(placed, f)) continue;  // only in rooms under 5 m
    placed.push_back(f);
    const Vec3f colour = r.paint.colour();
    Material m = t == Texturing::Textured ? textured(r.paint) : textureless(r.paint, colour);
    if (t == Texturing::Textured) m.colour_a = colour;
    s.add(make_yawed_box({centre.x(), centre.y(), 0.5 * height}, {0.5 * width, 0.5 * depth, 0.5 * height},
                         std::atan2(dir.y(), dir.x())),
          m);
  }
}

/// A table at the centre with a sphere and a cylinder on it, sized to stay `clearance` inside the loop.
void add_centre(Scene& s, Draws& r, double free_radius, Texturing t) {
  if (free_radius < 0.3) return;
  Draw& d = r.shape;
  const double hx = d.uniform(0.2, std::min(0.6, free_radius / std::sqrt(2.0)));
  const double hy = d.uniform(0.2, std::min(0.6, free_radius / std::sqrt(2.0)));
  const double top = d.uniform(0.5, 0.9);
  s.add(make_yawed_box({0.0, 0.0, 0.5 * top}, {hx, hy, 0.5 * top}, d.uniform(0.0, kPi)),
        material(r.paint, t));
  const double radius = d.uniform(0.08, std::min(0.25, 0.8 * std::min(hx, hy)));
  s.add(Sphere{{0.3 * hx, -0.3 * hy, top + radius}, radius}, material(r.paint, t));
  const double cylinder_radius = d.uniform(0.04, 0.12), cylinder_top = top + d.uniform(0.15, 0.4);
  s.add(VerticalCylinder{{-0.4 * hx, 0.4 * hy}, cylinder_radius, top, cylinder_top}, material(r.paint, t));
}

}  // namespace

namespace {
constexpr NameTable<Texturing, 3> kTexturingNames{{{Texturing::Textured, "textured"},
                                                   {Texturing::Textureless, "textureless"},
                                                   {Texturing::Mixed, "mixed"}}};
constexpr NameTable<SceneKind, 3> kSceneKindNames{
    {{SceneKind::Default, "default"}, {SceneKind::Random, "random"}, {SceneKind::Building, "building"}}};
}  // namespace

std::string to_string(Texturing t) {
  return name_of(kTexturingNames, t);
}

Texturing parse_texturing(const std::string& name) {
  return value_of(kTexturingNames, name, "texturing");
}

void RandomSceneConfig::validate(const std::string& what) const {
  validate_fields(what, *this);
}

SceneAndLoop make_random_scene(std::uint64_t seed, const RandomSceneConfig& c) {
  c.validate("random scene");
  Draws draws{Draw(seed), Draw(seed ^ 0x9E3779B97F4A7C15ull)};
  Draw& d = draws.shape;
  const double ex = d.uniform(c.min_extent, c.max_extent), ey = d.uniform(c.min_extent, c.max_extent);
  const Room room{Vec3(-0.5 * ex, -0.5 * ey, 0.0),
                  Vec3(0.5 * ex, 0.5 * ey, d.uniform(c.min_height, c.max_height))};
  std::array<Material, 6> walls;
  for (Material& m : walls) m = material(draws.paint, c.texturing);
  SceneAndLoop r{Scene(room, walls), LoopShape{}};

  // The loop: an ellipse `clearance` inside the wall band, around the centre, looking inward and across.
  LoopShape& loop = r.loop;
  loop.centre = Vec2::Zero();
  loop.semi_axes = Vec2(0.5 * ex, 0.5 * ey) - Vec2::Constant(c.wall_band + c.clearance + kLoopExcursion);
  loop.loop_radius = 0.15;
  loop.yaw_offset = d.uniform(0.7, 0.9) * kPi;
  loop.height = d.uniform(1.3, 1.5);

  std::vector<Footprint> placed;
  if (c.repeated_row) add_repeated_row(r.scene, draws, c, c.texturing, placed);
  const int n = d.integer(c.min_wall_objects, c.max_wall_objects);
  for (int i = 0; i < n; ++i) add_wall_object(r.scene, draws, c, c.texturing, placed);
  add_centre(r.scene, draws, std::min(loop.semi_axes.x(), loop.semi_axes.y()) - c.clearance - kLoopExcursion,
             c.texturing);
  return r;
}

std::string to_string(SceneKind kind) {
  return name_of(kSceneKindNames, kind);
}

SceneKind parse_scene_kind(const std::string& name) {
  return value_of(kSceneKindNames, name, "scene");
}

SceneAndLoop make_synth_scene(const SynthConfig& config) {
  if (config.scene == SceneKind::Random) return make_random_scene(config.seed, config.random);
  if (config.scene == SceneKind::Building) {
    Building b = make_building(config.seed, config.building);
    return {std::move(b.scene), LoopShape{}, std::move(b.path)};
  }
  return {make_default_scene(config.seed), LoopShape{}};
}

std::vector<Pose> synth_trajectory(const SynthConfig& config, const SceneAndLoop& scene) {
  if (!scene.path.empty()) return path_trajectory(config.frames, scene.path, config.building);
  return trajectory(config, scene.loop);
}

}  // namespace fdslam::sim
