#pragma once
// The synthetic loop of the pipeline tests, rendered on demand.
#include <optional>
#include <vector>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/pipeline/system.hpp"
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
  static double timestamp(std::size_t i) { return 1.0 + static_cast<double>(i) / 30.0; }
  RgbdFrame frame(std::size_t i) const {
    RgbdFrame f = sim::render_frame(scene, camera(), poses[i], config.noise, 1000 + i, config.noise_model);
    f.index = i;
    f.timestamp = timestamp(i);
    return f;
  }
};

/// The pipeline's defaults with coarser voxels, which keep the tests fast at 320x240.
inline PipelineConfig small_config() {
  PipelineConfig c;
  c.tsdf.voxel_size = 0.02;
  c.tsdf.truncation = 0.08;
  return c;
}

/// A frame's world pose against the ground truth, in a world that is frame 0's camera: T_true^-1 T_estimate.
inline Pose world_pose_error(const SyntheticSequence& seq, const System& system, const FrameRecord& f) {
  return (seq.poses[0].inverse() * seq.poses[f.index]).inverse() * system.T_world_camera(f);
}

/// The ground truth of the given frames of the sequence.
inline std::vector<io::StampedPose> ground_truth_of(const SyntheticSequence& seq,
                                                    const std::vector<std::size_t>& frames) {
  std::vector<io::StampedPose> gt;
  for (const std::size_t i : frames) gt.push_back({SyntheticSequence::timestamp(i), seq.poses[i]});
  return gt;
}

}  // namespace fdslam::pipeline
