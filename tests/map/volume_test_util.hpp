#pragma once
// Volumes for the tests of saved and compact volumes (volume_codec, volume_handle).
#include <gtest/gtest.h>

#include <cstring>

#include "fdslam/map/tsdf_volume.hpp"
#include "map_test_util.hpp"

namespace fdslam::map::testing {

/// The sphere-and-plane scene fused from five views with colour (a few hundred blocks).
inline TsdfVolume fused_scene() {
  const AnalyticScene scene;
  const PinholeCamera camera = small_camera(160, 120);
  TsdfVolume volume;
  for (int i = 0; i < 5; ++i) {
    const Vec3 eye(0.2 * (i - 2), 0.05 * i, -0.3);
    const Pose T = look_at(eye, scene.centre);
    const auto f = render(scene, camera, T);
    volume.integrate(f.depth, f.colour, camera, T);
  }
  return volume;
}

/// Every block, coordinate, voxel and surface flag equal, in the same pool order.
inline void expect_same_volume(const TsdfVolume& a, const TsdfVolume& b) {
  ASSERT_EQ(a.num_blocks(), b.num_blocks());
  EXPECT_EQ(a.config().voxel_size, b.config().voxel_size);
  EXPECT_EQ(a.config().truncation, b.config().truncation);
  EXPECT_EQ(a.config().max_weight, b.config().max_weight);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.num_blocks(); ++i) {
    const auto k = static_cast<std::int32_t>(i);
    differ += a.pool().coord(k) != b.pool().coord(k);
    differ += std::memcmp(a.pool().block(k).voxels, b.pool().block(k).voxels, sizeof(VoxelBlock)) != 0;
    differ += a.has_surface(k) != b.has_surface(k);
    differ += std::memcmp(&a.crossing_mask(k), &b.crossing_mask(k), sizeof(CrossingMask)) != 0;
    differ += b.find_block(a.pool().coord(k)) != k;
  }
  EXPECT_EQ(differ, 0u);
}

}  // namespace fdslam::map::testing
