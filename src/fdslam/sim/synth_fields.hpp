#pragma once
// The synthetic sequence's fields, with their bounds (core/config_fields.hpp): synth.* in the YAML.
#include <optional>

#include "fdslam/core/camera_fields.hpp"
#include "fdslam/core/config_fields.hpp"
#include "fdslam/sim/camera_effects.hpp"
#include "fdslam/sim/noise_model.hpp"
#include "fdslam/sim/synth_config.hpp"

namespace fdslam::sim {

/// Room the small loops and the height wobble of the random room's loop take beyond its base ellipse (m).
inline constexpr double kLoopExcursion = 0.2;
/// The camera's circle in a room of the building keeps this far from its side walls (m).
inline constexpr double kCameraInset = 1.1;

template <class Io>
void visit(Io& io, RandomSceneConfig& c) {
  io.field("min_extent", c.min_extent, positive);
  io.field("max_extent", c.max_extent);
  io.check(c.min_extent <= c.max_extent, "max_extent",
           text("must be at least min_extent (got ", c.max_extent, " < ", c.min_extent, ")"));
  io.field("min_height", c.min_height, at_least(2.0));  // the camera flies at 1.3-1.5 m
  io.field("max_height", c.max_height);
  io.check(c.min_height <= c.max_height, "max_height",
           text("must be at least min_height (got ", c.max_height, " < ", c.min_height, ")"));
  io.field("min_wall_objects", c.min_wall_objects, non_negative);
  io.field("max_wall_objects", c.max_wall_objects);
  io.check(
      c.min_wall_objects <= c.max_wall_objects, "max_wall_objects",
      text("must be at least min_wall_objects (got ", c.max_wall_objects, " < ", c.min_wall_objects, ")"));
  io.field("wall_band", c.wall_band, above(0.2));
  io.field("clearance", c.clearance, positive);
  // The loop's semi-axes must leave the camera room to move.
  io.check(
      0.5 * c.min_extent - c.wall_band - c.clearance - kLoopExcursion >= 0.5, "min_extent",
      text("of ", c.min_extent,
           " m leaves no room for the camera loop (need min_extent >= 2 (wall_band + clearance + 0.7 m))"));
  io.field("repeated_row", c.repeated_row);
  named(
      io, "texturing", c.texturing, [](Texturing t) { return to_string(t); }, parse_texturing);
}

template <class Io>
void visit(Io& io, BuildingConfig& c) {
  constexpr double kMinRoom = 2.0 * kCameraInset + 1.0;  // m: the camera circles inside each room
  io.field("rooms_per_side", c.rooms_per_side, at_least(1));
  io.field("room_width", c.room_width, at_least(kMinRoom));
  io.field("room_depth", c.room_depth, at_least(kMinRoom));
  io.field("corridor_width", c.corridor_width, at_least(1.6));
  io.field("height", c.height, at_least(2.0));
  io.field("door_width", c.door_width, at_least(1.0));
  io.check(
      c.door_width <= c.room_width - 0.5, "door_width",
      text("must be at most room_width - 0.5 m (got ", c.door_width, " with room_width ", c.room_width, ")"));
  io.field("wall_thickness", c.wall_thickness, positive);
  io.field("revisit", c.revisit);
  io.field("max_step", c.max_step, positive);
  io.field("identical_rooms", c.identical_rooms);
}

template <class Io>
void visit(Io& io, CameraEffects& c) {
  io.field("exposure_amplitude", c.exposure_amplitude, non_negative);
  io.field("exposure_period", c.exposure_period, positive);
  io.field("white_balance_amplitude", c.white_balance_amplitude, non_negative);
  io.field("vignetting", c.vignetting, in_range(0.0, below(1.0)));
}

template <class Io>
void visit(Io& io, NoiseModel& m) {
  io.field("lateral_sigma_px", m.lateral_sigma_px);
  io.field("disparity_constant", m.disparity_constant);
  io.field("disparity_sigma_px", m.disparity_sigma_px);
  io.field("disparity_quantum_px", m.disparity_quantum_px);
  io.field("grazing_cos", m.grazing_cos);
  io.field("dropout_ramp_cos", m.dropout_ramp_cos);
  io.field("min_depth", m.min_depth);
  io.field("max_depth", m.max_depth);
  io.field("colour_sigma", m.colour_sigma);
}

/// The camera (intrinsics, distortion) is checked as any camera is, by SynthConfig::validate.
template <class Io>
void visit(Io& io, SynthConfig& c) {
  named(
      io, "scene", c.scene, [](SceneKind k) { return to_string(k); }, parse_scene_kind);
  section_used_if(io, c.scene == SceneKind::Random, "random", [&](auto& s) { visit(s, c.random); });
  section_used_if(io, c.scene == SceneKind::Building, "building", [&](auto& s) { visit(s, c.building); });
  io.field("frames", c.frames, at_least(1));
  io.field("first_frames", c.first_frames);
  io.field("blackout_begin", c.blackout_begin);
  io.field("blackout_end", c.blackout_end);
  io.check(c.blackout_begin <= c.blackout_end && c.blackout_end <= c.frames, "blackout_end",
           text("and blackout_begin must make a range [", c.blackout_begin, ", ", c.blackout_end,
                ") within the ", c.frames, " frames"));
  io.field("width", c.width, in_range(1, 16384));  // px
  io.field("height", c.height, in_range(1, 16384));
  {
    std::optional<Distortion> lens;  // none: null in the YAML
    if (!c.distortion.none()) lens = c.distortion;
    visit_distortion(io, lens);
    c.distortion = lens.value_or(Distortion{});
  }
  io.section("camera_effects", [&](auto& s) { visit(s, c.camera_effects); });
  io.field("noise", c.noise);
  io.field("seed", c.seed);
  io.field("fps", c.fps, positive);
  io.field("start_time", c.start_time, non_negative);
  io.field("depth_scale", c.depth_scale, positive);
  io.section("noise_model", [&](auto& s) { visit(s, c.noise_model); });
}

}  // namespace fdslam::sim
