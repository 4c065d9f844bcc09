#include "fdslam/sim/building.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fdslam/core/error.hpp"
#include "fdslam/sim/random_materials.hpp"
#include "fdslam/sim/synth_fields.hpp"
#include "fdslam/sim/trajectory.hpp"

namespace fdslam::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kSamplesPerSegment = 400;

/// A wall segment from a to b (floor plane, axis-aligned) as a solid box of the building's height.
void add_wall(Scene& s, const BuildingConfig& c, const Vec2& a, const Vec2& b, Draw& paint) {
  const Vec2 mid = 0.5 * (a + b);
  const double length = (b - a).norm();
  if (length < 1e-6) return;
  const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
  s.add(make_yawed_box({mid.x(), mid.y(), 0.5 * c.height},
                       {0.5 * length, 0.5 * c.wall_thickness, 0.5 * c.height}, yaw),
        textured(paint));
}

/// The wall along y = y0 from x = 0 to the end, with a door gap centred on each room.
void add_door_wall(Scene& s, const BuildingConfig& c, double y0, Draw& paint) {
  double x = 0.0;
  for (int i = 0; i < c.rooms_per_side; ++i) {
    const double door = (i + 0.5) * c.room_width;
    add_wall(s, c, {x, y0}, {door - 0.5 * c.door_width, y0}, paint);
    x = door + 0.5 * c.door_width;
  }
  add_wall(s, c, {x, y0}, {c.rooms_per_side * c.room_width, y0}, paint);
}

/// Furniture along the side and back walls of the room [x0, x0 + width] x [y0, y1] (the door wall at
/// y = door_y is left clear), drawn from `shape`, each texture painted from `origin` (Material::origin).
void furnish(Scene& s, const BuildingConfig& c, double x0, double y0, double y1, double door_y, Draw& shape,
             Draw& paint, const Vec3& origin) {
  const auto painted = [&] {
    Material m = textured(paint);
    m.origin = origin;
    return m;
  };
  const double band = kCameraInset - 0.45;  // furniture depth, clear of the camera's circle
  const double back_y = std::abs(door_y - y0) < 1e-9 ? y1 : y0;
  const double inward = back_y < door_y ? 1.0 : -1.0;  // from the back wall into the room
  const int n = shape.integer(3, 5);
  for (int k = 0; k < n; ++k) {
    const double depth = shape.uniform(0.25, band), width = shape.uniform(0.4, 1.1);
    const double h = shape.uniform(0.4, std::min(2.0, c.height - 0.3));
    const double half = 0.5 * c.wall_thickness;
    Vec2 centre;
    double yaw = 0.0;
    const int wall = k % 3;  // back, left, right in turn
    if (wall == 0) {
      centre = {x0 + shape.uniform(0.2 + 0.5 * width, c.room_width - 0.2 - 0.5 * width),
                back_y + inward * (half + 0.5 * depth + 0.01)};
    } else {
      const double x =
          wall == 1 ? x0 + half + 0.5 * depth + 0.01 : x0 + c.room_width - half - 0.5 * depth - 0.01;
      const double lo = std::min(back_y, door_y), hi = std::max(back_y, door_y);
      // The half of the side wall toward the back: the door side stays free for walking in.
      const double mid = 0.5 * (lo + hi);
      const double y = back_y < door_y ? shape.uniform(lo + 0.3 + 0.5 * width, mid)
                                       : shape.uniform(mid, hi - 0.3 - 0.5 * width);
      centre = {x, y};
      yaw = 0.5 * kPi;
    }
    if (shape.chance(0.3)) {
      s.add(VerticalCylinder{centre, 0.5 * depth, 0.0, h}, painted());
    } else {
      s.add(make_yawed_box({centre.x(), centre.y(), 0.5 * h}, {0.5 * width, 0.5 * depth, 0.5 * h}, yaw),
            painted());
    }
  }
}

double corridor_y(const BuildingConfig& c) {
  return c.room_depth + 0.5 * c.corridor_width;
}

/// Into room i of row `row` (0: y < corridor, 1: beyond it) through its door, once round it looking across
/// it, and back out into the corridor (walking backwards, still looking into the room).
void visit_room(std::vector<PathPoint>& path, const BuildingConfig& c, int i, int row) {
  const double x = (i + 0.5) * c.room_width, yc = corridor_y(c);
  const double side = row == 0 ? -1.0 : 1.0;  // from the corridor toward the room
  const double door_y = row == 0 ? c.room_depth : c.room_depth + c.corridor_width;
  const Vec2 centre(x, door_y + side * 0.5 * c.room_depth);
  const double a = 0.5 * c.room_width - kCameraInset, b = 0.5 * c.room_depth - kCameraInset;
  const double into = side > 0 ? 0.5 * kPi : -0.5 * kPi;  // yaw looking into the room
  path.push_back({{x, yc + 0.1 * side}, into});
  path.push_back({{x, door_y}, into});
  const double start = side > 0 ? -0.5 * kPi : 0.5 * kPi;  // angle of the circle's door-side point
  constexpr int kSteps = 8;
  for (int k = 0; k <= kSteps; ++k) {
    const double theta = start - 2.0 * kPi * k / kSteps;  // clockwise seen from above
    const Vec2 p = centre + Vec2(a * std::cos(theta), b * std::sin(theta));
    path.push_back({p, theta + kPi});  // looking through the centre
  }
  path.push_back({{x, door_y}, into});
  path.push_back({{x, yc - 0.1 * side}, into});
}

/// Along the corridor to just before the door of room i, looking ahead and toward the row-0 wall.
void walk_to(std::vector<PathPoint>& path, const BuildingConfig& c, int i, double direction) {
  const double x = (i + 0.5) * c.room_width - direction * 1.2;
  path.push_back({{x, corridor_y(c)}, direction > 0 ? -kPi / 6.0 : -5.0 * kPi / 6.0});
}

}  // namespace

void BuildingConfig::validate(const std::string& what) const {
  validate_fields(what, *this);
}

Building make_building(std::uint64_t seed, const BuildingConfig& c) {
  c.validate("synth.building");
  const double length = c.rooms_per_side * c.room_width;
  const double depth = 2.0 * c.room_depth + c.corridor_width;
  Draw shape(seed * 2 + 1), paint(seed * 2 + 2);
  std::array<Material, 6> outer;
  for (Material& m : outer) m = textured(paint);
  Room room;
  room.min = Vec3(0.0, 0.0, 0.0);
  room.max = Vec3(length, depth, c.height);
  Building b{Scene(room, outer), {}};
  b.scene.light().position = Vec3(0.5 * length, 0.5 * depth, c.height - 0.2);
  add_door_wall(b.scene, c, c.room_depth, paint);
  add_door_wall(b.scene, c, c.room_depth + c.corridor_width, paint);
  for (int i = 1; i < c.rooms_per_side; ++i) {  // between neighbouring rooms
    const double x = i * c.room_width;
    add_wall(b.scene, c, {x, 0.0}, {x, c.room_depth}, paint);
    add_wall(b.scene, c, {x, c.room_depth + c.corridor_width}, {x, depth}, paint);
  }
  for (int i = 0; i < c.rooms_per_side; ++i) {
    const double x0 = i * c.room_width;
    for (int row = 0; row < 2; ++row) {
      const double y0 = row == 0 ? 0.0 : c.room_depth + c.corridor_width;
      const double y1 = row == 0 ? c.room_depth : depth;
      const double door_y = row == 0 ? c.room_depth : c.room_depth + c.corridor_width;
      if (!c.identical_rooms) {
        furnish(b.scene, c, x0, y0, y1, door_y, shape, paint, Vec3::Zero());
        continue;
      }
      // The same draws for every room, the texture moved with the room: a shifted (row 1: mirrored) copy.
      Draw same_shape(seed * 2 + 101), same_paint(seed * 2 + 102);
      furnish(b.scene, c, x0, y0, y1, door_y, same_shape, same_paint, Vec3(x0, y0, 0.0));
    }
  }
  b.path.push_back({{0.8, corridor_y(c)}, -kPi / 6.0});
  for (int i = 0; i < c.rooms_per_side; ++i) {
    walk_to(b.path, c, i, 1.0);
    visit_room(b.path, c, i, 0);
    visit_room(b.path, c, i, 1);
  }
  if (c.revisit) {
    for (int i = c.rooms_per_side - 1; i >= 0; --i) {
      walk_to(b.path, c, i, -1.0);
      visit_room(b.path, c, i, 1);
      visit_room(b.path, c, i, 0);
    }
  }
  return b;
}

PathTrajectory::PathTrajectory(const std::vector<PathPoint>& waypoints, double height, double pitch)
    : height_(height), pitch_(pitch) {
  assert(waypoints.size() >= 2);
  double yaw = waypoints.front().yaw;
  for (const PathPoint& w : waypoints) {
    // Unwrapped: each yaw within half a turn of the one before, so the camera turns the short way.
    yaw += std::remainder(w.yaw - yaw, 2.0 * kPi);
    points_.emplace_back(w.position.x(), w.position.y(), yaw);
  }
  const int samples = kSamplesPerSegment * static_cast<int>(points_.size() - 1);
  cumulative_.resize(static_cast<std::size_t>(samples) + 1, 0.0);
  Vec3 previous = curve(0.0);
  for (int i = 1; i <= samples; ++i) {
    const Vec3 p = curve(static_cast<double>(i) / samples);
    // Arc length in position, plus the turn at 0.5 m per radian: turning on the spot still takes frames.
    cumulative_[std::size_t(i)] = cumulative_[std::size_t(i) - 1] +
                                  std::hypot((p - previous).head<2>().norm(), 0.5 * (p.z() - previous.z()));
    previous = p;
  }
}

Vec3 PathTrajectory::curve(double u) const {
  const double x = std::clamp(u, 0.0, 1.0) * static_cast<double>(points_.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), points_.size() - 2);
  const double t = x - static_cast<double>(i);
  const auto at = [&](std::ptrdiff_t k) {
    return points_[std::size_t(std::clamp<std::ptrdiff_t>(k, 0, std::ptrdiff_t(points_.size()) - 1))];
  };
  const Vec3 &p0 = at(std::ptrdiff_t(i) - 1), &p1 = at(std::ptrdiff_t(i)), &p2 = at(std::ptrdiff_t(i) + 1),
             &p3 = at(std::ptrdiff_t(i) + 2);
  // Catmull-Rom (uniform): passes through p1 at t = 0 and p2 at t = 1.
  return 0.5 * ((2.0 * p1) + (p2 - p0) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t * t +
                (3.0 * p1 - p0 - 3.0 * p2 + p3) * t * t * t);
}

Pose PathTrajectory::pose(double s) const {
  const Vec3 p = curve(parameter_at_arc_length(cumulative_, s));
  const double d = std::clamp(s, 0.0, 1.0) * length();  // m along the path: the wobbles' phase
  const double z = height_ + 0.08 * std::sin(0.9 * d);
  const double pitch = pitch_ + 0.06 * std::sin(0.7 * d + 0.5);
  const double roll = 0.03 * std::sin(1.1 * d);
  return camera_pose({p.x(), p.y(), z}, p.z(), pitch, roll);
}

std::vector<Pose> path_trajectory(std::size_t frames, const std::vector<PathPoint>& path,
                                  const BuildingConfig& config) {
  if (frames == 0) throw InputError("synth: frames must be at least 1");
  const PathTrajectory trajectory(path);
  const double step = trajectory.length() / static_cast<double>(std::max<std::size_t>(1, frames - 1));
  if (step > config.max_step)
    throw InputError(
        "synth: the building's path is " + std::to_string(trajectory.length()) +
        " m long: " + std::to_string(frames) + " frames move the camera " + std::to_string(100.0 * step) +
        " cm a frame, more than synth.building.max_step; give --frames " +
        std::to_string(static_cast<std::size_t>(std::ceil(trajectory.length() / config.max_step)) + 1) +
        " or more");
  return sample_frames(frames, [&](double s) { return trajectory.pose(s); });
}

}  // namespace fdslam::sim
