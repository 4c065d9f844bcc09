#pragma once
// The camera path of the synthetic sequence: a closed, smooth loop around the room's centre with a few small
// loops along the way, moving at constant speed, with smooth yaw / pitch / roll. Parameterised by
// normalised time s in [0, 1]; pose(0) == pose(1).
#include <cstddef>
#include <functional>
#include <numbers>
#include <vector>

#include "fdslam/core/types.hpp"
#include "fdslam/sim/synth_config.hpp"

namespace fdslam::sim {

/// Shape of the loop (world z up, metres, radians). Defaults suit the default scene: the camera keeps
/// >= 0.5 m from every surface.
struct LoopShape {
  Vec2 centre = Vec2(0.0, 0.0);       ///< centre of the base ellipse (xy)
  Vec2 semi_axes = Vec2(1.30, 0.95);  ///< base ellipse semi-axes along x and y
  double height = 1.40;               ///< mean camera height
  double height_amplitude = 0.12;     ///< height varies by up to about this (two cycles per loop)
  std::vector<double> loop_at = {0.08, 0.42, 0.72};  ///< curve parameter of each small loop's middle
  double loop_radius = 0.15;                         ///< radius of the small loops
  double loop_span = 0.06;                     ///< curve-parameter span over which each small loop is traced
  double yaw_offset = 0.8 * std::numbers::pi;  ///< view yaw minus position angle (0.5 pi = along the path,
                                               ///< pi = toward the centre)
  double yaw_wobble = 0.3;                     ///< amplitude of the yaw oscillation (2 cycles per loop)
  double pitch = -0.25;                        ///< mean pitch (negative looks down)
  double pitch_wobble = 0.10;                  ///< amplitude (3 cycles per loop)
  double roll_wobble = 0.04;                   ///< amplitude (4 cycles per loop)
};

/// The loop, reparameterised by arc length so the camera moves at constant speed.
class LoopTrajectory {
 public:
  explicit LoopTrajectory(const LoopShape& shape = {});
  /// T_world_camera at normalised time s in [0, 1] (clamped).
  Pose pose(double s) const;
  /// Position only (m).
  Vec3 position(double s) const;
  /// Length of the whole loop (m).
  double length() const { return cumulative_.back(); }

 private:
  Vec3 curve(double u) const;  ///< position at curve parameter u in [0, 1]
  double parameter_at(double s) const;

  LoopShape shape_;
  std::vector<double> cumulative_;  ///< arc length at u = i / (size - 1)
};

/// Camera orientation + position: looks along yaw (about world z, 0 = +x) and pitch (positive up), then
/// rolls by `roll` about the optical axis. Camera axes: x right, y down, z forward.
Pose camera_pose(const Vec3& position, double yaw, double pitch, double roll = 0.0);
/// A camera at `position` looking at `target`, with the image's up as close to world +z as possible.
Pose look_at(const Vec3& position, const Vec3& target);

/// Constant speed along a sampled curve: `cumulative` holds the arc length at u = i / (size - 1) (from 0);
/// returns the curve parameter u in [0, 1] at the fraction s (clamped) of the whole length.
double parameter_at_arc_length(const std::vector<double>& cumulative, double s);

/// pose(s) of `frames` frames at s = i / (frames - 1) (a single frame at s = 0). Throws InputError when
/// frames is 0.
std::vector<Pose> sample_frames(std::size_t frames, const std::function<Pose(double)>& pose);

/// T_world_camera of each of config.frames frames along the loop of `shape`: frame i at s = i / (frames - 1),
/// so the last pose is the first (a closed loop). Throws InputError when config.frames is 0.
std::vector<Pose> trajectory(const SynthConfig& config, const LoopShape& shape = {});

}  // namespace fdslam::sim
