// The AVX2 integration kernel must reproduce the scalar reference kernel bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "fdslam/map/integrate_simd.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "map_test_util.hpp"

namespace fdslam::map {
namespace {

using testing::AnalyticScene;
using testing::look_at;
using testing::render;
using testing::small_camera;

/// A rendered view made harder: depth noise, holes (0 and NaN), depths beyond the range, a colour ramp.
testing::RenderedFrame noisy_view(const AnalyticScene& scene, const PinholeCamera& camera, const Pose& T,
                                  std::mt19937& rng) {
  testing::RenderedFrame f = render(scene, camera, T);
  std::normal_distribution<float> noise(0.0f, 0.004f);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      float& d = f.depth.at<float>(v, u);
      const float r = uniform(rng);
      if (r < 0.03f)
        d = 0.0f;
      else if (r < 0.05f)
        d = std::numeric_limits<float>::quiet_NaN();
      else if (r < 0.06f)
        d = 9.0f;  // beyond max_depth
      else if (d > 0.0f)
        d += noise(rng);
      f.colour.at<cv::Vec3b>(v, u) =
          cv::Vec3b(static_cast<std::uint8_t>(u % 256), static_cast<std::uint8_t>(v % 256),
                    static_cast<std::uint8_t>((u + v) % 256));
    }
  return f;
}

/// Voxels of `a` that differ from `b` (every byte compared); blocks missing in b count all their voxels.
std::size_t differing_voxels(const TsdfVolume& a, const TsdfVolume& b) {
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.num_blocks(); ++i) {
    const auto index = static_cast<std::int32_t>(i);
    const std::int32_t other = b.find_block(a.pool().coord(index));
    if (other < 0) {
      differ += kBlockVoxels;
      continue;
    }
    const VoxelBlock& x = a.pool().block(index);
    const VoxelBlock& y = b.pool().block(other);
    for (int k = 0; k < kBlockVoxels; ++k)
      differ += std::memcmp(&x.voxels[k], &y.voxels[k], sizeof(Voxel)) != 0;
  }
  return differ;
}

// Both kernels on 24 noisy views; with `depth_weight_power` > 0 the weights follow the depth.
void expect_simd_equals_scalar(int depth_weight_power) {
  SCOPED_TRACE("depth_weight_power " + std::to_string(depth_weight_power));
  const AnalyticScene scene;
  const PinholeCamera camera = small_camera(160, 120);
  TsdfConfig config;
  config.voxel_size = 0.01;
  config.truncation = 0.03;
  config.max_weight = 8.0;  // so saturated free-space voxels (skipped updates) occur
  config.depth_weight_power = depth_weight_power;
  config.depth_weight_near = 0.3;  // within the views' depths: some weights 1, some less
  TsdfConfig scalar_config = config;
  scalar_config.simd = false;
  TsdfVolume simd(config), scalar(scalar_config);
  std::mt19937 rng(7);
  for (int i = 0; i < 24; ++i) {
    const double a = 0.15 * i;
    const Vec3 eye(0.5 * std::sin(a), 0.15 * std::cos(1.3 * a), -0.2 - 0.3 * std::cos(a));
    const Pose T = look_at(eye, scene.centre);
    const auto f = noisy_view(scene, camera, T, rng);
    // Half the frames without colour: the kernel's no-colour path.
    const cv::Mat colour = i % 2 ? f.colour : cv::Mat();
    simd.integrate(f.depth, colour, camera, T);
    scalar.integrate(f.depth, colour, camera, T);
  }
  ASSERT_EQ(simd.num_blocks(), scalar.num_blocks());
  ASSERT_GT(simd.num_blocks(), 50u);
  std::size_t observed = 0, saturated = 0;
  for (std::size_t i = 0; i < scalar.num_blocks(); ++i)
    for (const Voxel& v : scalar.pool().block(static_cast<std::int32_t>(i)).voxels) {
      observed += v.weight > 0;
      saturated += v.weight >= 8 * kWeightScale && v.tsdf == encode_tsdf(1.0f);
    }
  EXPECT_GT(observed, 10000u);
  if (depth_weight_power == 0) {  // fractional weights rarely reach the cap
    EXPECT_GT(saturated, 100u);
  }
  EXPECT_EQ(differing_voxels(simd, scalar), 0u);
  EXPECT_EQ(differing_voxels(scalar, simd), 0u);

  // The voxel signs, from which ray-casting's surface flags and crossing masks come, are the scalar ones too.
  std::size_t with_surface = 0, signs_differ = 0;
  for (std::size_t i = 0; i < scalar.num_blocks(); ++i) {
    const VoxelBlock& block = scalar.pool().block(static_cast<std::int32_t>(i));
    const BlockSigns x = block_signs(block), y = block_signs_avx2(block);
    with_surface += has_negative(x);
    signs_differ += std::memcmp(&x, &y, sizeof(BlockSigns)) != 0;
  }
  EXPECT_GT(with_surface, 20u);
  EXPECT_LT(with_surface, scalar.num_blocks());
  EXPECT_EQ(signs_differ, 0u);
}

TEST(IntegrateSimd, ReproducesTheScalarKernelBitForBit) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2: only the scalar kernel runs here";
  expect_simd_equals_scalar(0);
  expect_simd_equals_scalar(2);
}

}  // namespace
}  // namespace fdslam::map
