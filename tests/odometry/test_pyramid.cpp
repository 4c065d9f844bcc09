#include <gtest/gtest.h>

#include <cmath>

#include "fdslam/core/error.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "odometry_test_util.hpp"

namespace fdslam::odometry {
namespace {

/// A fronto-parallel plane at z metres, with a square at z_near in the middle.
cv::Mat step_depth(const PinholeCamera& c, float z, float z_near) {
  cv::Mat d(c.height, c.width, CV_32FC1, cv::Scalar(z));
  d(cv::Rect(c.width / 4, c.height / 4, c.width / 2, c.height / 2)).setTo(z_near);
  return d;
}

TEST(Pyramid, LevelSizesAndCameras) {
  const PinholeCamera cam;  // 640 x 480
  const cv::Mat depth = step_depth(cam, 2.0f, 1.0f);
  const cv::Mat rgb(cam.height, cam.width, CV_8UC3, cv::Scalar(100, 150, 200));
  const FramePyramid p = build_pyramid(depth, rgb, cam, 3, cv::Size(320, 240));
  ASSERT_EQ(p.levels.size(), 3u);
  EXPECT_EQ(p.levels[0].points.size(), cv::Size(320, 240));
  EXPECT_EQ(p.levels[2].points.size(), cv::Size(80, 60));
  EXPECT_DOUBLE_EQ(p.levels[0].camera.fx, cam.scaled(0.5).fx);
  EXPECT_DOUBLE_EQ(p.levels[2].camera.cx, cam.scaled(0.5).scaled(0.5).scaled(0.5).cx);
  EXPECT_NEAR(p.levels[1].intensity.at<float>(10, 10), (0.299 * 100 + 0.587 * 150 + 0.114 * 200) / 255.0,
              2e-3);
}

TEST(Pyramid, PointsAndNormalsOfAPlane) {
  const PinholeCamera cam = testing::small_camera();
  const cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(1.5f));
  const FramePyramid p = build_pyramid(depth, cv::Mat(), cam, 2);
  const SurfaceImage& s = p.levels[1];
  EXPECT_TRUE(s.intensity.empty());
  // Border pixels have no normal; interior ones point at the camera (-z).
  EXPECT_FALSE(s.valid(0, 0));
  for (int v = 1; v < s.points.rows - 1; v += 7)
    for (int u = 1; u < s.points.cols - 1; u += 7) {
      ASSERT_TRUE(s.valid(u, v));
      const cv::Vec3f n = s.normals.at<cv::Vec3f>(v, u), q = s.points.at<cv::Vec3f>(v, u);
      EXPECT_NEAR(n[2], -1.0f, 1e-5);
      EXPECT_NEAR(q[2], 1.5f, 1e-6);
      const Vec3 expected = s.camera.unproject(u, v, 1.5);
      EXPECT_NEAR(q[0], expected.x(), 1e-5);
    }
}

TEST(Pyramid, DownsamplingDoesNotMixDepths) {
  const PinholeCamera cam = testing::small_camera();
  const cv::Mat depth = step_depth(cam, 3.0f, 1.0f);
  const FramePyramid p = build_pyramid(depth, cv::Mat(), cam, 3);
  for (const SurfaceImage& s : p.levels)
    for (int v = 0; v < s.points.rows; ++v)
      for (int u = 0; u < s.points.cols; ++u) {
        if (!s.valid(u, v)) continue;
        const float z = s.points.at<cv::Vec3f>(v, u)[2];
        ASSERT_TRUE(std::abs(z - 1.0f) < 1e-5 || std::abs(z - 3.0f) < 1e-5) << z;
      }
  const SurfaceImage model = testing::surface_from_depth(depth, cv::Mat(), cam);
  for (const SurfaceImage& s : build_model_pyramid(model, 3))
    for (int v = 0; v < s.points.rows; ++v)
      for (int u = 0; u < s.points.cols; ++u) {
        if (!s.valid(u, v)) continue;
        const float z = s.points.at<cv::Vec3f>(v, u)[2];
        ASSERT_TRUE(std::abs(z - 1.0f) < 1e-5 || std::abs(z - 3.0f) < 1e-5) << z;
      }
}

TEST(Pyramid, ModelPyramidMatchesFramePyramidOnAPlane) {
  const PinholeCamera cam = testing::small_camera();
  const cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(2.0f));
  const auto models = build_model_pyramid(testing::surface_from_depth(depth, cv::Mat(), cam), 3);
  ASSERT_EQ(models.size(), 3u);
  EXPECT_EQ(models[2].points.size(), cv::Size(80, 60));
  const cv::Vec3f q = models[2].points.at<cv::Vec3f>(30, 40);
  const Vec3 expected = models[2].camera.unproject(40, 30, 2.0);
  EXPECT_NEAR(q[0], expected.x(), 1e-5);
  EXPECT_NEAR(q[1], expected.y(), 1e-5);
}

TEST(Pyramid, BadInputThrows) {
  const PinholeCamera cam = testing::small_camera();
  const cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(2.0f));
  const cv::Mat small_rgb(10, 10, CV_8UC3);
  EXPECT_THROW(build_pyramid(depth, small_rgb, cam, 3), InputError);
  EXPECT_THROW(build_pyramid(cv::Mat(10, 10, CV_32FC1), cv::Mat(), cam, 3), InputError);
  EXPECT_THROW(build_pyramid(depth, cv::Mat(), cam, 3, cv::Size(100, 75)), InputError);
  cv::Mat depth16;
  depth.convertTo(depth16, CV_16U);
  EXPECT_THROW(build_pyramid(depth16, cv::Mat(), cam, 3), InputError);
}

}  // namespace
}  // namespace fdslam::odometry
