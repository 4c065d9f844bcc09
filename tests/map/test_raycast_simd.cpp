// A ray-cast with the AVX2 packets (march, surface sample) must write the very image of the scalar loop.
#include <gtest/gtest.h>

#include <cstring>

#include "fdslam/map/raycast_simd.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "map_test_util.hpp"
#include "room_test_util.hpp"

namespace fdslam::map {
namespace {

/// Pixels whose point, normal or intensity differ in any byte (NaN misses compare equal to NaN misses).
int differing_pixels(const SurfaceImage& a, const SurfaceImage& b) {
  int differ = 0;
  for (int v = 0; v < a.points.rows; ++v)
    for (int u = 0; u < a.points.cols; ++u)
      differ +=
          std::memcmp(&a.points.at<cv::Vec3f>(v, u), &b.points.at<cv::Vec3f>(v, u), sizeof(cv::Vec3f)) ||
          std::memcmp(&a.normals.at<cv::Vec3f>(v, u), &b.normals.at<cv::Vec3f>(v, u), sizeof(cv::Vec3f)) ||
          std::memcmp(&a.intensity.at<float>(v, u), &b.intensity.at<float>(v, u), sizeof(float));
  return differ;
}

/// The room fused from noisy frames (holes, dropouts at grazing angles: unobserved voxels next to observed
/// ones), ray-cast with and without the packet march from the fused poses, from poses between and beside
/// them, and at both resolutions the pipeline uses (320 and 640 wide, whole packets; 100 wide: a tail of 4
/// pixels past the last packet).
TEST(RaycastSimd, ReproducesTheScalarRayCastBitForBit) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2: only the scalar ray-cast runs here";
  const testing::SyntheticRoom room;
  const PinholeCamera fuse_camera = testing::small_camera(320, 240);
  TsdfConfig config;
  TsdfConfig scalar_config = config;
  scalar_config.simd = false;
  const TsdfVolume packets = room.fuse(fuse_camera, 12, config, true);
  const TsdfVolume scalar = room.fuse(fuse_camera, 12, scalar_config, true);
  ASSERT_TRUE(packets.uses_avx2());
  ASSERT_FALSE(scalar.uses_avx2());
  ASSERT_EQ(packets.num_blocks(), scalar.num_blocks());
  Pose offset = Pose::Identity();
  offset.linear() = Eigen::AngleAxisd(0.2, Vec3(0.3, 1.0, 0.1).normalized()).toRotationMatrix();
  offset.translation() = Vec3(0.15, -0.05, 0.1);
  const Pose beside = room.poses[6] * offset;
  Pose between = room.poses[3];
  between.translation() = 0.5 * (room.poses[3].translation() + room.poses[4].translation());
  for (const PinholeCamera& camera :
       {testing::small_camera(320, 240), testing::small_camera(640, 480), testing::small_camera(100, 80)})
    for (const Pose& T : {room.poses[0], room.poses[11], beside, between}) {
      const SurfaceImage a = packets.raycast(camera, T), b = scalar.raycast(camera, T);
      EXPECT_GT(b.num_valid(), std::size_t(camera.width * camera.height / 2)) << camera.width;
      EXPECT_EQ(differing_pixels(a, b), 0) << camera.width << "x" << camera.height;
    }
}

}  // namespace
}  // namespace fdslam::map
