// The crossing masks of blocks and the ray-casting depth bounds built from them: every zero crossing a pixel
// ray meets must lie inside its tile's bounds (ray-casting skips everything outside them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fdslam/map/integrate_kernels.hpp"
#include "fdslam/map/range_image.hpp"
#include "fdslam/map/sample_kernels.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "map_test_util.hpp"
#include "room_test_util.hpp"

namespace fdslam::map {
namespace {

bool bit(const CrossingMask& m, int x, int y, int z) {
  return (m.rows[y + kBlockSize * z] >> x) & 1u;
}

/// Signs of a block cut by the plane x = 3.5: observed, negative at x <= 3, positive beyond.
BlockSigns plane_signs() {
  BlockSigns s;
  for (int row = 0; row < kBlockSize * kBlockSize; ++row) {
    s.negative[row] = 0x0F;
    s.positive[row] = 0xF0;
  }
  return s;
}

TEST(CrossingMask, MarksNegativeVoxelsNextToPositiveOnesAndOnBlockFaces) {
  const CrossingMask m = crossing_mask_of(plane_signs());
  for (int z = 0; z < kBlockSize; ++z)
    for (int y = 0; y < kBlockSize; ++y)
      for (int x = 0; x < kBlockSize; ++x) {
        const bool face = x == 0 || y == 0 || z == 0 || y == kBlockMask || z == kBlockMask;
        const bool expected = x <= 3 && (x == 3 || face);  // x = 7 is positive, so its face adds nothing
        EXPECT_EQ(bit(m, x, y, z), expected) << x << " " << y << " " << z;
      }
}

TEST(CrossingMask, InteriorNegativeVoxelsFarFromPositiveOnesAreNotMarked) {
  BlockSigns s;
  for (auto& row : s.negative) row = 0xFF;   // all behind the surface
  s.positive[3 + kBlockSize * 3] = 1u << 3;  // but voxel (3, 3, 3)
  s.negative[3 + kBlockSize * 3] &= static_cast<std::uint8_t>(~(1u << 3));
  const CrossingMask m = crossing_mask_of(s);
  EXPECT_TRUE(has_negative(s));
  EXPECT_TRUE(bit(m, 2, 2, 2));  // a diagonal neighbour of the positive voxel
  EXPECT_TRUE(bit(m, 4, 3, 4));
  EXPECT_FALSE(bit(m, 3, 3, 3));  // positive itself
  EXPECT_FALSE(bit(m, 5, 3, 3));  // two voxels away, inside the block
  EXPECT_FALSE(bit(m, 6, 6, 6));
  EXPECT_TRUE(bit(m, 6, 6, 7));  // on a face
}

TEST(CrossingMask, UnobservedVoxelsAreNeverMarked) {
  BlockSigns s;  // nothing observed
  EXPECT_FALSE(has_negative(s));
  const CrossingMask m = crossing_mask_of(s);
  for (const std::uint8_t row : m.rows) EXPECT_EQ(row, 0);
}

/// The first + to - sign change of the trilinear TSDF on the ray of pixel (u, v), by dense sampling
/// (0.1 voxel): the interval [z_a, z_b] holding it, or false when there is none in [z0, z1].
bool first_crossing(const TsdfVolume& volume, const PinholeCamera& camera, const Pose& T_volume_camera, int u,
                    int v, float z0, float z1, float& z_a, float& z_b) {
  const VolumeView vol = volume.view();
  const float inv = 1.0f / volume.voxel_size();
  const Vec3 o = T_volume_camera.translation() * inv;
  const Vec3 d = T_volume_camera.linear() * camera.unproject(u, v, 1.0) * inv;
  const float dz = 0.1f / float(d.norm());
  BlockCache cache;
  bool have_prev = false;
  float f_prev = 0.0f;
  for (float z = z0; z <= z1; z += dz) {
    const Vec3 q = o + double(z) * d;
    float f = 0.0f;
    const bool ok = sample_tsdf(vol, Float3{float(q.x()), float(q.y()), float(q.z())}, cache, f);
    if (ok && have_prev && f_prev > 0.0f && f <= 0.0f) {
      z_a = z - dz;
      z_b = z;
      return true;
    }
    have_prev = ok;
    f_prev = f;
  }
  return false;
}

void expect_bounds_hold(const TsdfVolume& volume, const PinholeCamera& camera, const Pose& T_volume_camera,
                        int stride, float max_median_slack_voxels, float z_near = 0.2f, float z_far = 4.0f) {
  const RangeImage range =
      compute_range_image(volume, to_camera_f(camera), to_rigid_f(T_volume_camera.inverse()), z_near, z_far);
  int crossings = 0, outside = 0;
  std::vector<double> slack;
  for (int v = 0; v < camera.height; v += stride)
    for (int u = 0; u < camera.width; u += stride) {
      float z_a = 0.0f, z_b = 0.0f;
      if (!first_crossing(volume, camera, T_volume_camera, u, v, z_near, z_far, z_a, z_b)) continue;
      ++crossings;
      const bool inside = z_b >= range.begin(u, v) && z_a <= range.end(u, v);
      outside += !inside;
      if (inside) slack.push_back((z_a - range.begin(u, v)) / volume.voxel_size());
    }
  EXPECT_GT(crossings, 100);
  EXPECT_EQ(outside, 0) << "of " << crossings << " crossings";
  std::sort(slack.begin(), slack.end());
  const double median = slack.empty() ? 1e9 : slack[slack.size() / 2];
  EXPECT_LT(median, max_median_slack_voxels);  // how far before the crossing rays start (z-depth, voxels)
}

TEST(RangeImage, BoundsEveryCrossingOnThePixelRaysOfTheAnalyticScene) {
  const testing::AnalyticScene scene;
  const PinholeCamera camera = testing::small_camera(320, 240);
  TsdfVolume volume;
  for (int i = 0; i < 5; ++i) {
    const Pose T = testing::look_at(scene.centre + Vec3(0.3 * (i - 2), 0.1 * i, -1.0), scene.centre);
    const auto f = testing::render(scene, camera, T);
    volume.integrate(f.depth, f.colour, camera, T);
  }
  // A view between the integrated ones, one from a side (grazing plane), one close to the sphere.
  // Median slacks measured: 1.7, 3.6, 1.0 voxels (the old per-block boxes: ~20 on RedKitchen).
  expect_bounds_hold(volume, camera, testing::look_at(scene.centre + Vec3(0.15, 0.05, -0.9), scene.centre), 3,
                     2.5f);
  expect_bounds_hold(volume, camera, testing::look_at(scene.centre + Vec3(0.8, 0.0, -0.5), scene.centre), 3,
                     5.5f);
  expect_bounds_hold(volume, camera, testing::look_at(scene.centre + Vec3(0.0, 0.0, -0.45), scene.centre), 3,
                     1.5f);
  // 1.5 cm in front of the sphere with a near plane of 5 mm: the groups' boxes reach in front of the near
  // plane and project wide (the slack is not bounded here).
  expect_bounds_hold(volume, camera, testing::look_at(scene.centre + Vec3(0.0, 0.0, -0.265), scene.centre), 8,
                     1e9f, 0.005f, 1.0f);
}

TEST(RangeImage, BoundsEveryCrossingInTheSyntheticRoomAtBothResolutions) {
  const testing::SyntheticRoom room;
  const PinholeCamera camera = PinholeCamera{};
  const TsdfVolume volume = room.fuse(camera, 8);
  // Median slacks measured: 5.3 and 5.8 voxels.
  expect_bounds_hold(volume, camera, room.poses[4], 9, 8.0f);  // 640x480: tiles of 4 px
  expect_bounds_hold(volume, camera.scaled(0.5), room.poses[9], 5,
                     8.5f);  // 320x240, tiles of 2 px, a new pose
}

}  // namespace
}  // namespace fdslam::map
