#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/sim/render.hpp"
#include "map_test_util.hpp"
#include "room_test_util.hpp"

namespace fdslam::map {
namespace {

using testing::AnalyticScene;
using testing::look_at;
using testing::render;
using testing::small_camera;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::infinity();
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * double(v.size() - 1))];
}

Pose view(const AnalyticScene& scene, double angle) {
  return look_at(scene.centre + Vec3(std::sin(angle), 0.15 * std::cos(3.0 * angle), -std::cos(angle)),
                 scene.centre);
}

/// The sphere scene fused from 7 views around it.
TsdfVolume sphere_volume(const AnalyticScene& scene) {
  const PinholeCamera camera = small_camera(320, 240);
  TsdfVolume volume;
  for (int i = 0; i < 7; ++i) {
    const Pose T = view(scene, -0.6 + 0.2 * i);
    const auto f = render(scene, camera, T);
    volume.integrate(f.depth, f.colour, camera, T);
  }
  return volume;
}

struct Errors {
  std::vector<double> depth;  ///< |z - z_true| (m), pixels away from occlusion boundaries
  std::vector<double> angle;  ///< normal error (deg), pixels seen at incidence < 45 degrees
  int expected = 0, valid = 0;
};

/// True when the true depth within +-2 pixels varies by more than 5 cm (an occlusion boundary, where the
/// projective TSDF smears the foreground's band sideways).
bool near_depth_edge(const AnalyticScene& scene, const PinholeCamera& camera, const Pose& T, int u, int v,
                     double z) {
  for (int dv = -2; dv <= 2; ++dv)
    for (int du = -2; du <= 2; ++du) {
      const auto t = scene.intersect(T.translation(), T.linear() * camera.unproject(u + du, v + dv, 1.0));
      if (!t || std::abs(*t - z) > 0.05) return true;
    }
  return false;
}

Errors compare(const SurfaceImage& image, const AnalyticScene& scene, const Pose& T_world_camera) {
  Errors e;
  const PinholeCamera& camera = image.camera;
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const Vec3 d = T_world_camera.linear() * camera.unproject(u, v, 1.0);
      Vec3 n_world;
      const auto t = scene.intersect(T_world_camera.translation(), d, &n_world);
      if (!t) continue;
      ++e.expected;
      if (!image.valid(u, v)) continue;
      ++e.valid;
      const cv::Vec3f p = image.points.at<cv::Vec3f>(v, u);
      const cv::Vec3f n = image.normals.at<cv::Vec3f>(v, u);
      if (!near_depth_edge(scene, camera, T_world_camera, u, v, *t)) e.depth.push_back(std::abs(p[2] - *t));
      const Vec3 n_true = T_world_camera.linear().transpose() * n_world;
      const double c = std::clamp(n_true.dot(Vec3(n[0], n[1], n[2])), -1.0, 1.0);
      const double incidence = std::acos(std::abs(n_world.dot(d.normalized())));
      if (incidence < 45.0 * std::numbers::pi / 180.0)
        e.angle.push_back(std::acos(c) * 180.0 / std::numbers::pi);
      EXPECT_NEAR(Vec3(n[0], n[1], n[2]).norm(), 1.0, 1e-4);
      EXPECT_NEAR(p[0], camera.unproject(u, v, p[2]).x(), 1e-5);
    }
  return e;
}

TEST(Raycast, DepthAndNormalsMatchTheAnalyticScene) {
  const AnalyticScene scene;
  const TsdfVolume volume = sphere_volume(scene);
  const double voxel = volume.voxel_size();
  for (const double angle : {-0.4, 0.1, 0.25}) {  // two integrated views and one between them
    for (const PinholeCamera& camera : {small_camera(320, 240), small_camera(160, 120)}) {
      const Pose T = view(scene, angle);
      const SurfaceImage image = volume.raycast(camera, T);
      ASSERT_EQ(image.points.size(), cv::Size(camera.width, camera.height));
      const Errors e = compare(image, scene, T);
      EXPECT_GT(e.valid, 0.97 * e.expected) << "angle " << angle;
      EXPECT_LT(percentile(e.depth, 0.5), 0.2 * voxel) << "angle " << angle;
      EXPECT_LT(percentile(e.depth, 0.99), 1.0 * voxel) << "angle " << angle;
      // Rays that pass through the sphere's rim, seen at grazing angles, and hit the wall behind it. A
      // crossing there has unobserved voxels just behind it; before the ray-cast learned to bracket it
      // anyway, 1.0 % of these pixels did that (3 cm truncation).
      const auto gross = std::count_if(e.depth.begin(), e.depth.end(), [](double x) { return x > 0.05; });
      EXPECT_LT(double(gross), 0.005 * double(e.depth.size())) << "angle " << angle;
      // Normals: central differences of a TSDF made with nearest-pixel depth lookups; at grazing incidence
      // the pixel staircase tilts them by several degrees, so they are checked below 45 degrees.
      EXPECT_LT(percentile(e.angle, 0.5), 1.0) << "angle " << angle;
      EXPECT_LT(percentile(e.angle, 0.9), 3.0) << "angle " << angle;
    }
  }
}

TEST(Raycast, IntensityIsTheGreyOfTheFusedColourAndMissesAreNaN) {
  AnalyticScene scene;
  const TsdfVolume volume = sphere_volume(scene);
  const PinholeCamera camera = small_camera(160, 120);
  const SurfaceImage image = volume.raycast(camera, view(scene, 0.0));
  const double grey = (0.299 * 200 + 0.587 * 100 + 0.114 * 50) / 255.0;
  EXPECT_NEAR(image.intensity.at<float>(60, 80), grey, 2.0 / 255.0);
  // Looking away from everything: no surface anywhere.
  const SurfaceImage away = volume.raycast(camera, look_at(scene.centre, scene.centre + Vec3(0, 0, -1)));
  for (int v = 0; v < camera.height; v += 7)
    for (int u = 0; u < camera.width; u += 7) {
      EXPECT_FALSE(away.valid(u, v));
      EXPECT_TRUE(std::isnan(away.normals.at<cv::Vec3f>(v, u)[0]));
    }
}

TEST(Raycast, EmptyVolumeGivesNoSurface) {
  const TsdfVolume volume;
  const PinholeCamera camera = small_camera(64, 48);
  const SurfaceImage image = volume.raycast(camera, Pose::Identity());
  EXPECT_EQ(cv::countNonZero(image.points.reshape(1) == image.points.reshape(1)), 0);  // all NaN
}

TEST(Raycast, SyntheticRoomDepthMatchesTheRenderer) {
  const testing::SyntheticRoom room;
  const PinholeCamera camera = PinholeCamera{}.scaled(0.5);
  const TsdfVolume volume = room.fuse(camera, 6);
  const Pose& T = room.poses[3];
  const RgbdFrame truth = sim::render_frame(room.scene, camera.scaled(0.5), T, false, 1);
  const SurfaceImage image = volume.raycast(camera.scaled(0.5), T);
  std::vector<double> errors;
  int expected = 0;
  for (int v = 0; v < truth.depth.rows; ++v)
    for (int u = 0; u < truth.depth.cols; ++u) {
      const float z = truth.depth.at<float>(v, u);
      if (z <= 0.2f || z > 4.0f) continue;
      ++expected;
      if (image.valid(u, v)) errors.push_back(std::abs(image.points.at<cv::Vec3f>(v, u)[2] - z));
    }
  EXPECT_GT(errors.size(), 0.95 * expected);
  EXPECT_LT(percentile(errors, 0.5), 0.2 * volume.voxel_size());
  EXPECT_LT(percentile(errors, 0.95), 1.0 * volume.voxel_size());
}

}  // namespace
}  // namespace fdslam::map
