#pragma once
// Sub-maps and views of the synthetic loop for the stage tests (verification, front-end, relocaliser): exact
// ground truth, 320x240, the pipeline tests' coarse voxels.
#include <cstddef>
#include <memory>

#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/map/volume_handle.hpp"
#include "synthetic_sequence.hpp"

namespace fdslam::pipeline {

struct StageScene {
  SyntheticSequence seq{/*noise=*/false};
  map::TsdfConfig tsdf = small_config().tsdf;

  /// Frames first .. first + count - 1 fused in frame `first`'s camera frame (a sub-map keyed there).
  std::shared_ptr<map::VolumeHandle> submap(std::size_t first, std::size_t count) const {
    map::TsdfVolume volume(tsdf);
    for (std::size_t i = first; i < first + count; ++i) {
      const RgbdFrame f = seq.frame(i);
      volume.integrate(f.depth, f.colour, seq.camera(), seq.poses[first].inverse() * seq.poses[i]);
    }
    return std::make_shared<map::VolumeHandle>(std::move(volume));
  }
  /// The true pose of frame b's camera in frame a's.
  Pose T_a_b(std::size_t a, std::size_t b) const { return seq.poses[a].inverse() * seq.poses[b]; }
};

}  // namespace fdslam::pipeline
