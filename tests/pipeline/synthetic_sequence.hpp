#pragma once
// The synthetic loop of the pipeline tests, rendered on demand.
#include <optional>
#include <vector>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/sim/random_scene.hpp"
#include "fdslam/sim/render.hpp"
#include "fdslam/sim/scene.hpp"
#include "fdslam/sim/trajectory.hpp"

namespace fdslam::pipeline {

// The synthetic loop (320x240) of the default room, or of random room 1 painted as asked, rendered on demand.
struct SyntheticSequence {
  sim::SynthConfig config;
  sim::Scene scene;
  std::vector<Pose> poses;
  explicit SyntheticSequence(bool noise, std::optional<sim::Texturing> random_room = std::nullopt)
      : config(make_config(noise, random_room)), scene(sim::make_synth_scene(config).scene) {
    poses = sim::trajectory(config, sim::make_synth_scene(config).loop);  // 600 frames over the loop
  }
  static sim::SynthConfig make_config(bool noise, std::optional<sim::Texturing> random_room) {
    sim::SynthConfig c;
    c.width = 320;
    c.height = 240;
    c.noise = noise;
    if (random_room) c.scene = sim::SceneKind::Random, c.random.texturing = *random_room;
    return c;
  }
  PinholeCamera camera() const { return config.camera(); }
  RgbdFrame frame(std::size_t i) const {
    RgbdFrame f = sim::render_frame(scene, camera(), poses[i], config.noise, 1000 + i, config.noise_model);
    f.index = i;
    f.timestamp = 1.0 + static_cast<double>(i) / 30.0;
    return f;
  }
};

}  // namespace fdslam::pipeline
