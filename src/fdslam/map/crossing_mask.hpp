#pragma once
// The per-block mask of where a zero crossing can be: a plain type of the volume's public face, computed by
// the integration kernels (crossing_mask_of, integrate_kernels.hpp) and read by ray-casting's range image.
#include <cstdint>

#include "fdslam/map/voxel.hpp"

namespace fdslam::map {

/// Where in a block a + to - zero crossing of the trilinear TSDF can be: bit x of rows[y + 8 z] marks
/// voxel (x, y, z). A crossing cell (its 8 corners observed, of both signs) has a corner n with tsdf <= 0
/// next to a corner with tsdf > 0, so the crossing lies within one voxel of n on every axis. Marked are
/// the voxels that can be such an n: observed with tsdf <= 0 and either an observed tsdf > 0 voxel among
/// their 26 neighbours in the block, or on a face of the block (their neighbours beyond it are not
/// looked at). Ray-casting splats the marked voxels to bound where rays can meet the surface.
struct CrossingMask {
  std::uint8_t rows[kBlockSize * kBlockSize] = {};
};

}  // namespace fdslam::map
