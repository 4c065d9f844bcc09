#pragma once
// The synthetic room (sim's default scene and trajectory) fused into a TSDF, for map tests that need a
// realistic multi-surface volume with exact poses.
#include <vector>

#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/sim/render.hpp"
#include "fdslam/sim/trajectory.hpp"

namespace fdslam::map::testing {

struct SyntheticRoom {
  sim::Scene scene = sim::make_default_scene(1);
  std::vector<Pose> poses = [] {
    sim::SynthConfig config;
    config.frames = 40;
    return sim::trajectory(config);
  }();

  /// The first `frames` frames seen by `camera` (noise-free unless `noise`), fused at their true poses.
  TsdfVolume fuse(const PinholeCamera& camera, int frames, const TsdfConfig& config = {},
                  bool noise = false) const {
    TsdfVolume volume(config);
    for (int i = 0; i < frames; ++i)
      volume.integrate(sim::render_frame(scene, camera, poses[static_cast<std::size_t>(i)], noise,
                                         static_cast<std::uint64_t>(i + 1)),
                       camera, poses[static_cast<std::size_t>(i)]);
    return volume;
  }
};

}  // namespace fdslam::map::testing
