#pragma once
// Random rooms for place-recognition training and evaluation: a room of random size, furniture from
// primitives along its walls and around its centre, textured or nearly textureless surfaces, and a row of
// identical shapes in different colours (repeated geometry that only colour tells apart), with a camera
// loop that keeps clear of everything. World frame: z up, metres.
#include <cstdint>

#include "fdslam/sim/building.hpp"
#include "fdslam/sim/scene.hpp"
#include "fdslam/sim/trajectory.hpp"

namespace fdslam::sim {

/// A scene and the camera's way through it: the loop around its centre, clear of every surface, or (when
/// not empty) the path through its waypoints.
struct SceneAndLoop {
  Scene scene;
  LoopShape loop;
  std::vector<PathPoint> path = {};
};

/// The same seed gives the same scene and loop (on any platform: draws come from std::mt19937_64 bits).
SceneAndLoop make_random_scene(std::uint64_t seed, const RandomSceneConfig& config = {});

/// The scene a synthetic sequence shows: make_default_scene(config.seed) with the default loop,
/// make_random_scene(config.seed, config.random) with its loop, or make_building(config.seed,
/// config.building) with its path.
SceneAndLoop make_synth_scene(const SynthConfig& config);
/// T_world_camera of each of config.frames frames along the scene's loop or path (throws InputError as
/// trajectory and path_trajectory do).
std::vector<Pose> synth_trajectory(const SynthConfig& config, const SceneAndLoop& scene);

}  // namespace fdslam::sim
