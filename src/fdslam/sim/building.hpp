#pragma once
// A building for the bounded-memory benchmark: two rows of rooms on either side of a corridor, each room
// entered through a door in the corridor wall, with furniture along its walls. The camera walks the
// corridor, goes into each room, circles it looking across it and comes back out; a second pass goes back
// through the rooms in reverse order (revisits: loops and relocalisations into old sub-maps). World frame:
// z up, metres; the building spans x in [0, rooms_per_side * room_width], y in [0, 2 room_depth + corridor].
#include <cstdint>
#include <string>
#include <vector>

#include "fdslam/core/types.hpp"
#include "fdslam/sim/scene.hpp"
#include "fdslam/sim/synth_config.hpp"

namespace fdslam::sim {

/// A point of the camera path: where the camera is (floor plane) and where it looks (yaw about world z,
/// 0 = +x, rad).
struct PathPoint {
  Vec2 position = Vec2::Zero();
  double yaw = 0.0;
};

struct Building {
  Scene scene;
  std::vector<PathPoint> path;  ///< waypoints; the camera follows a smooth curve through them
};

/// The same seed gives the same building (furniture and textures).
Building make_building(std::uint64_t seed, const BuildingConfig& config = {});

/// The camera along a smooth curve through waypoints (Catmull-Rom in position and unwrapped yaw),
/// reparameterised by arc length so it moves at constant speed, at a fixed height with small height, pitch
/// and roll wobbles.
class PathTrajectory {
 public:
  explicit PathTrajectory(const std::vector<PathPoint>& waypoints, double height = 1.4, double pitch = -0.2);
  /// T_world_camera at normalised time s in [0, 1] (clamped).
  Pose pose(double s) const;
  double length() const { return cumulative_.back(); }  ///< m

 private:
  Vec3 curve(double u) const;  ///< (x, y, yaw) at curve parameter u in [0, 1]

  std::vector<Vec3> points_;  ///< (x, y, unwrapped yaw)
  double height_, pitch_;
  std::vector<double> cumulative_;
};

/// T_world_camera of `frames` frames along the path (frame i at s = i / (frames - 1)). Throws InputError
/// when frames is 0, or when a frame would move the camera more than config.max_step (naming the frames
/// that would be needed).
std::vector<Pose> path_trajectory(std::size_t frames, const std::vector<PathPoint>& path,
                                  const BuildingConfig& config);

}  // namespace fdslam::sim
