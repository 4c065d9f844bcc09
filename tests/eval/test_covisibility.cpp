#include <gtest/gtest.h>

#include "fdslam/core/error.hpp"
#include "fdslam/eval/covisibility.hpp"
#include "map/map_test_util.hpp"

namespace fdslam::eval {
namespace {

using map::testing::AnalyticScene;
using map::testing::render;
using map::testing::small_camera;

Pose camera_at(const Vec3& t, double yaw = 0.0) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitY()).toRotationMatrix();
  T.translation() = t;
  return T;
}

TEST(Covisibility, SameViewAgreesEverywhere) {
  AnalyticScene scene;
  const PinholeCamera camera = small_camera();
  const Pose T = camera_at(Vec3::Zero());
  const cv::Mat d = render(scene, camera, T).depth;
  const Covisibility c = covisibility(d, d, camera, Pose::Identity());
  EXPECT_EQ(c.reference_points, long(camera.width / 4) * (camera.height / 4));
  EXPECT_EQ(c.agreeing_points, c.reference_points);
  EXPECT_TRUE(c.shares_view(0.4));
}

TEST(Covisibility, FractionFollowsTheOverlap) {
  AnalyticScene scene;
  scene.has_sphere = false;  // a plane at z = 1.5 filling the view
  const PinholeCamera camera = small_camera();
  const double width_at_plane = 1.5 * camera.width / camera.fx;
  for (const double shift : {0.25, 0.5, 0.75}) {
    const Pose T_w_ref = camera_at(Vec3::Zero());
    const Pose T_w_src = camera_at(Vec3(shift * width_at_plane, 0.0, 0.0));
    const cv::Mat ref = render(scene, camera, T_w_ref).depth;
    const cv::Mat src = render(scene, camera, T_w_src).depth;
    const Covisibility c = covisibility(ref, src, camera, T_w_ref.inverse() * T_w_src);
    EXPECT_NEAR(c.fraction(), 1.0 - shift, 0.04) << "shift " << shift;
    EXPECT_EQ(c.shares_view(0.4), shift < 0.6);
    // A wrong relative pose (the identity) puts the source surface where the reference sees none of it.
    const Covisibility wrong = covisibility(ref, src, camera, camera_at(Vec3(0, 0, 0.2)));
    EXPECT_LT(wrong.fraction(), 0.01);
  }
}

TEST(Covisibility, OccludedSourcePointsDoNotCount) {
  // The reference sees only the plane; the source sees a sphere in front of it, which hides part of the
  // plane from the source: those reference cells have no agreeing source depth (the sphere is nearer).
  AnalyticScene with_sphere, plane;
  plane.has_sphere = false;
  with_sphere.radius = 0.3;
  const PinholeCamera camera = small_camera();
  const cv::Mat ref = render(plane, camera, Pose::Identity()).depth;
  const cv::Mat src = render(with_sphere, camera, Pose::Identity()).depth;
  const Covisibility c = covisibility(ref, src, camera, Pose::Identity());
  EXPECT_LT(c.fraction(), 0.9);
  EXPECT_GT(c.fraction(), 0.3);
}

TEST(Covisibility, RejectsBadImagesAndConfigs) {
  const PinholeCamera camera = small_camera();
  const cv::Mat ok(camera.height, camera.width, CV_32FC1, cv::Scalar(1.0f));
  const cv::Mat small(10, 10, CV_32FC1, cv::Scalar(1.0f));
  const cv::Mat u16(camera.height, camera.width, CV_16UC1, cv::Scalar(1000));
  EXPECT_THROW(covisibility(ok, small, camera, Pose::Identity()), InputError);
  EXPECT_THROW(covisibility(u16, ok, camera, Pose::Identity()), InputError);
  CovisibilityConfig bad;
  bad.alpha = 0.0;
  EXPECT_THROW(covisibility(ok, ok, camera, Pose::Identity(), bad), InputError);
  // No valid reference depth: nothing is shared.
  const cv::Mat zero(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f));
  EXPECT_FALSE(covisibility(zero, ok, camera, Pose::Identity()).shares_view(0.4));
}

}  // namespace
}  // namespace fdslam::eval
