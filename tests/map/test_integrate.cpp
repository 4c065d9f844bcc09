#include <gtest/gtest.h>

#include <cmath>

#include "fdslam/core/error.hpp"
#include "fdslam/map/integrate_kernels.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "input_error.hpp"
#include "map_test_util.hpp"

namespace fdslam::map {
namespace {

using testing::AnalyticScene;
using testing::look_at;
using testing::render;
using testing::small_camera;

/// Checks observed voxel centres within `band` of the surface against the true signed distance: all of them
/// (fraction = 1) or the given fraction within `tolerance`.
void expect_tsdf_matches(const TsdfVolume& volume, const AnalyticScene& scene, double band, double tolerance,
                         double fraction = 1.0) {
  const double s = volume.voxel_size();
  int checked = 0, within = 0;
  for (std::size_t b = 0; b < volume.num_blocks(); ++b) {
    const auto i = static_cast<std::int32_t>(b);
    const Eigen::Vector3i origin = volume.pool().coord(i) * kBlockSize;
    for (int k = 0; k < kBlockVoxels; ++k) {
      const Voxel& v = volume.pool().block(i).voxels[k];
      if (!v.weight) continue;
      const Vec3 p = (origin + Eigen::Vector3i(k % 8, (k / 8) % 8, k / 64)).cast<double>() * s;
      const double truth = scene.signed_distance(p);
      if (std::abs(truth) > band) continue;
      ++checked;
      const double error = std::abs(decode_tsdf(v.tsdf) * volume.truncation() - truth);
      within += error <= tolerance;
      if (fraction >= 1.0) {
        ASSERT_LE(error, tolerance) << p.transpose();
      }
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GE(within, fraction * checked);
}

TEST(Integrate, TsdfMatchesSignedDistanceOfATiltedPlane) {
  AnalyticScene scene;
  scene.has_sphere = false;
  scene.plane_normal = Vec3(0.0, -std::sin(0.5), -std::cos(0.5));  // tilted by ~29 degrees
  scene.plane_offset = scene.plane_normal.dot(Vec3(0.0, 0.0, 1.2));
  const PinholeCamera camera = small_camera(320, 240);
  TsdfVolume volume;
  const Pose T = Pose::Identity();
  const auto frame = render(scene, camera, T);
  volume.integrate(frame.depth, frame.colour, camera, T);
  EXPECT_GT(volume.num_blocks(), 0u);
  // Projective distance along z is true distance / cos(29 deg) = 1.14x: within a voxel near the surface.
  expect_tsdf_matches(volume, scene, 2.0 * volume.voxel_size(), volume.voxel_size());
}

TEST(Integrate, TsdfMatchesSignedDistanceOfASphereSeenFromSeveralViews) {
  const AnalyticScene scene;
  const PinholeCamera camera = small_camera(320, 240);
  TsdfVolume volume;
  for (int i = 0; i < 5; ++i) {
    const double a = -0.4 + 0.2 * i;
    const Pose T = look_at(scene.centre + Vec3(std::sin(a), 0.1, -std::cos(a)), scene.centre);
    const auto frame = render(scene, camera, T);
    volume.integrate(frame.depth, frame.colour, camera, T);
  }
  // Near the sphere's silhouettes a voxel just outside it is free space along rays that graze past it, so the
  // projective TSDF there is truncated (+mu) instead of the Euclidean distance: a few voxels are off.
  expect_tsdf_matches(volume, scene, 1.0 * volume.voxel_size(), volume.voxel_size(), 0.9);
  expect_tsdf_matches(volume, scene, 1.0 * volume.voxel_size(), 0.2 * volume.voxel_size(), 0.5);  // median
}

TEST(Integrate, AllZeroDepthAllocatesNothing) {
  const PinholeCamera camera = small_camera();
  TsdfVolume volume;
  volume.integrate(cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f)), cv::Mat(), camera,
                   Pose::Identity());
  EXPECT_EQ(volume.num_blocks(), 0u);
  EXPECT_FALSE(volume.sample(Vec3f(0.0f, 0.0f, 1.0f)).has_value());
}

TEST(Integrate, WeightsAreCappedAndColourFused) {
  TsdfConfig config;
  config.max_weight = 10.0;
  TsdfVolume volume(config);
  AnalyticScene scene;
  scene.has_sphere = false;
  const PinholeCamera camera = small_camera();
  const auto frame = render(scene, camera, Pose::Identity());
  for (int i = 0; i < 25; ++i) volume.integrate(frame.depth, frame.colour, camera, Pose::Identity());
  float max_weight = 0.0f;
  for (std::size_t b = 0; b < volume.num_blocks(); ++b)
    for (const Voxel& v : volume.pool().block(static_cast<std::int32_t>(b)).voxels)
      max_weight = std::max(max_weight, decode_weight(v.weight));
  EXPECT_FLOAT_EQ(max_weight, 10.0f);
  const auto s = volume.sample(Vec3f(0.01f, -0.02f, 1.495f));  // half a voxel in front of the plane z = 1.5
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->sdf, 0.005, 0.002);
  EXPECT_FLOAT_EQ(s->weight, 10.0f);
  EXPECT_NEAR(s->colour.x(), 200.0, 0.5);
  EXPECT_NEAR(s->colour.y(), 100.0, 0.5);
  EXPECT_NEAR(s->colour.z(), 50.0, 0.5);
}

// With depth_weight_power 2 an observation at 1.5 m weighs (1 / 1.5)^2 of one within 1 m; a surface seen
// from 1.5 m and from 0.75 m lands nearer the near view's measurement, in the weights' proportion.
TEST(Integrate, DepthWeightsFollowTheConfiguredPower) {
  TsdfConfig config;
  config.depth_weight_power = 2;
  config.depth_weight_near = 1.0;
  TsdfVolume volume(config);
  const PinholeCamera camera = small_camera();
  const cv::Mat far(camera.height, camera.width, CV_32FC1, cv::Scalar(1.5f));
  volume.integrate(far, cv::Mat(), camera, Pose::Identity());
  const auto once = volume.sample(Vec3f(0.01f, -0.02f, 1.495f));
  ASSERT_TRUE(once.has_value());
  EXPECT_NEAR(once->weight, 1.0 / (1.5 * 1.5), 0.01);
  // The same plane seen from 0.75 m nearer, measured 6 mm farther (weight 1 against 0.444).
  Pose T = Pose::Identity();
  T.translation().z() = 0.75;
  volume.integrate(cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(0.756f)), cv::Mat(), camera, T);
  const auto both = volume.sample(Vec3f(0.01f, -0.02f, 1.495f));
  ASSERT_TRUE(both.has_value());
  EXPECT_NEAR(both->weight, 1.0 + 1.0 / (1.5 * 1.5), 0.01);
  const double expected_sdf = (0.005 / (1.5 * 1.5) + 0.011) / (1.0 + 1.0 / (1.5 * 1.5));
  EXPECT_NEAR(both->sdf, expected_sdf, 0.0005);
  config.depth_weight_power = 5;
  EXPECT_THROW(TsdfVolume{config}, InputError);
}

// A voxel seen first in free space (no colour fused there) takes its first colour as it is; averaged against
// the colourless observations' weight it came out dark (before session 14: 1/3 of the colour here).
TEST(Integrate, FirstColourOfAVoxelSeenInFreeSpaceIsNotDarkened) {
  Voxel v;
  const float w = kWeightScale, max_weight = 64.0f * kWeightScale;
  fuse_voxel(v, 1.0f, w, {}, false, max_weight);  // free space: no colour
  fuse_voxel(v, 1.0f, w, {}, false, max_weight);
  fuse_voxel(v, 0.2f, w, {100.0f, 150.0f, 200.0f}, true, max_weight);
  EXPECT_EQ(v.r, 100);
  EXPECT_EQ(v.g, 150);
  EXPECT_EQ(v.b, 200);
  fuse_voxel(v, 0.1f, w, {40.0f, 150.0f, 200.0f}, true, max_weight);  // later colours are averaged
  EXPECT_LT(v.r, 100);
  EXPECT_GT(v.r, 40);
}

TEST(Integrate, IgnoresDepthOutsideTheRange) {
  const PinholeCamera camera = small_camera();
  TsdfVolume volume;
  volume.integrate(cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(9.0f)), cv::Mat(), camera,
                   Pose::Identity());
  volume.integrate(cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(0.1f)), cv::Mat(), camera,
                   Pose::Identity());
  EXPECT_EQ(volume.num_blocks(), 0u);
}

TEST(Integrate, RejectsBadInput) {
  const PinholeCamera camera = small_camera();
  TsdfVolume volume;
  const cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_THROW(
      volume.integrate(cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0f)), cv::Mat(), camera, Pose::Identity()),
      InputError);
  EXPECT_THROW(
      volume.integrate(cv::Mat(camera.height, camera.width, CV_16UC1), cv::Mat(), camera, Pose::Identity()),
      InputError);
  EXPECT_THROW(volume.integrate(depth, cv::Mat(5, 5, CV_8UC3), camera, Pose::Identity()), InputError);
  Pose bad = Pose::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_THROW(volume.integrate(depth, cv::Mat(), camera, bad), InputError);
  EXPECT_THROW(volume.raycast(camera, bad), InputError);
  TsdfConfig config;
  config.truncation = 0.001;
  EXPECT_THROW(TsdfVolume{config}, InputError);
}

// A config built in code is refused by the volume with the bound its field declares (map/tsdf_fields.hpp),
// in the words a config file setting the value gets.
TEST(TsdfVolume, RefusesAConfigOutOfItsFieldsBounds) {
  TsdfConfig config;
  config.voxel_size = -1.0;
  EXPECT_INPUT_ERROR(TsdfVolume{config}, "TSDF config: voxel_size must be positive (got -1)");
  config = {};
  config.truncation = 0.015;
  EXPECT_INPUT_ERROR(TsdfVolume{config},
                     "TSDF config: truncation must be >= 2 * voxel_size (got 0.015 with voxel_size 0.01)");
  config = {};
  config.max_weight = 256.0;
  EXPECT_INPUT_ERROR(TsdfVolume{config}, "TSDF config: max_weight must be in (0, 255] (got 256)");
  config.max_weight = 255.0;
  EXPECT_NO_THROW(TsdfVolume{config});
  config.depth_weight_power = 5;  // pipeline.experimental's
  EXPECT_INPUT_ERROR(TsdfVolume{config}, "TSDF config: depth_weight_power must be in [0, 4] (got 5)");
}

}  // namespace
}  // namespace fdslam::map
