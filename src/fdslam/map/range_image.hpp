#pragma once
// Conservative per-tile depth bounds for ray-casting (cf. InfiniTAM's "expected depths"): the z-range of all
// voxels near which a zero crossing can be (the blocks' crossing masks) whose +-1 voxel neighbourhood
// projects into each image tile, so rays start within a few voxels of the surface they meet instead of
// marching through empty and free space from the near plane.
#include <vector>

#include "fdslam/map/kernel_types.hpp"

namespace fdslam::map {

class TsdfVolume;

struct RangeImage {
  int tile = 4;  ///< tile edge in pixels
  int tiles_x = 0, tiles_y = 0;
  std::vector<float> z_min, z_max;  ///< per tile (row-major); z_min > z_max where no block projects

  float begin(int u, int v) const { return z_min[(v / tile) * tiles_x + u / tile]; }
  float end(int u, int v) const { return z_max[(v / tile) * tiles_x + u / tile]; }
};

/// Bounds for `camera` at T_camera_volume from the crossing voxels of the blocks in view between z_near
/// and z_far (m): every + to - crossing at a z-depth in [z_near, z_far] on the ray of a pixel centre lies
/// within its tile's [z_min, z_max]. Requires z_near > 0.
RangeImage compute_range_image(const TsdfVolume& volume, const CameraF& camera, const RigidF& T_camera_volume,
                               float z_near, float z_far);

}  // namespace fdslam::map
