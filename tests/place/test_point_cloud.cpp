#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "fdslam/core/error.hpp"
#include "fdslam/place/point_cloud.hpp"
#include "place/place_test_util.hpp"

namespace fdslam::place {
namespace {

using map::testing::AnalyticScene;

/// A sphere in front of a plane, fused from three views.
map::TsdfVolume fused_scene(const AnalyticScene& scene) {
  return testing::fused_scene(scene, {Vec3(0.0, 0.0, 0.0), Vec3(0.2, 0.05, 0.0), Vec3(-0.2, -0.05, 0.05)});
}

TEST(PointCloud, PointsLieOnTheSurfaceWithItsNormalAndColour) {
  const AnalyticScene scene;
  const map::TsdfVolume volume = fused_scene(scene);
  CloudConfig config;
  config.max_points = 1000;
  const CloudExtraction e = extract_cloud(volume, config);
  ASSERT_EQ(e.status, CloudStatus::Ok);
  EXPECT_LE(e.cloud.size(), config.max_points);
  EXPECT_GT(e.cloud.size(), 800u) << "the leaf should grow only as far as the budget needs";
  EXPECT_GT(e.surface_points, e.cloud.size());
  EXPECT_GT(e.leaf, config.min_leaf);
  ASSERT_EQ(e.cloud.colours.size(), e.cloud.size());
  ASSERT_EQ(e.cloud.normals.size(), e.cloud.size());
  std::vector<float> colour_error;
  double worst = 0.0, normal_dot = 0.0;
  int sphere = 0, with_normal = 0;
  for (std::size_t i = 0; i < e.cloud.size(); ++i) {
    const Vec3 p = e.cloud.points[i].cast<double>();
    const double d = scene.signed_distance(p);
    // A leaf average of a curved surface lies inside it by at most leaf^2 / (8 r).
    worst = std::max(worst, std::abs(d));
    EXPECT_NEAR(e.cloud.normals[i].norm(), 1.0f, 1e-5f);
    colour_error.push_back(
        (e.cloud.colours[i] - Vec3f(scene.colour[0], scene.colour[1], scene.colour[2]) / 255.0f).norm());
    if (std::abs((p - scene.centre).norm() - scene.radius) < 0.01 && std::abs(p.z() - 1.5) > 0.05) {
      ++sphere;
      // Away from the leaf-averaged silhouette the normal is the sphere's outward one.
      if ((p - scene.centre).normalized().z() < -0.5) {
        normal_dot += e.cloud.normals[i].cast<double>().dot((p - scene.centre).normalized());
        ++with_normal;
      }
    }
  }
  EXPECT_LT(worst, 0.01);
  // The voxels' fused colour. A voxel first seen in free space keeps colour 0 with weight 1, and later
  // in-band colours are averaged against that weight, so points at the sphere's silhouettes (grazing rays
  // that pass it see free space there) come out darker.
  std::sort(colour_error.begin(), colour_error.end());
  EXPECT_LT(colour_error[colour_error.size() / 2], 1.0f / 255.0f);
  EXPECT_LT(colour_error[colour_error.size() * 90 / 100], 0.05f);  // 4.6 % of the crossings are dark
  EXPECT_GT(sphere, 50);
  ASSERT_GT(with_normal, 20);
  EXPECT_GT(normal_dot / with_normal, 0.97);
}

TEST(PointCloud, IsDeterministicAndOrderedByLeaf) {
  const AnalyticScene scene;
  const CloudExtraction a = extract_cloud(fused_scene(scene));
  const CloudExtraction b = extract_cloud(fused_scene(scene));
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  for (std::size_t i = 0; i < a.cloud.size(); ++i) {
    EXPECT_EQ(a.cloud.points[i], b.cloud.points[i]);
    EXPECT_EQ(a.cloud.colours[i], b.cloud.colours[i]);
  }
  // The input order does not matter: a reversed dense cloud gives the same leaves.
  ColouredCloud dense;
  const TriangleMesh crossings = fused_scene(scene).extract_point_cloud();
  for (std::size_t i = crossings.vertices.size(); i-- > 0;) {
    dense.points.push_back(crossings.vertices[i]);
    dense.colours.push_back(crossings.colours[i].cast<float>() / 255.0f);
    dense.normals.push_back(crossings.normals[i]);
  }
  const CloudExtraction c = downsample(dense);
  ASSERT_EQ(c.cloud.size(), a.cloud.size());
  for (std::size_t i = 0; i < a.cloud.size(); ++i)
    EXPECT_LT((c.cloud.points[i] - a.cloud.points[i]).norm(), 1e-5f);
}

TEST(PointCloud, SmallCloudsKeepTheMinimumLeaf) {
  const map::TsdfVolume volume = fused_scene(AnalyticScene{});
  CloudConfig config;
  config.max_points = 1000000;
  const CloudExtraction e = extract_cloud(volume, config);
  EXPECT_EQ(e.leaf, config.min_leaf);
  EXPECT_LT(e.cloud.size(), 5000u);
}

// A budget of many thousand leaves (the leaf counting grows its table well past its first size): the leaf
// found keeps within the budget, and a leaf a few per cent smaller would not.
TEST(PointCloud, LargeBudgetsGetTheSmallestLeafThatFits) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 20.0f);
  ColouredCloud dense;
  for (int i = 0; i < 200000; ++i) {
    dense.points.emplace_back(u(rng), u(rng), 0.0f);  // a 20 m x 20 m floor
    dense.colours.emplace_back(0.5f, 0.5f, 0.5f);
    dense.normals.emplace_back(0.0f, 0.0f, 1.0f);
  }
  CloudConfig config;
  config.max_points = 40000;
  const CloudExtraction e = downsample(dense, config);
  EXPECT_LE(e.cloud.size(), config.max_points);
  EXPECT_GT(e.cloud.size(), 38000u);
  CloudConfig finer;
  finer.max_points = 1000000;
  finer.min_leaf = e.leaf / 1.05;
  EXPECT_GT(downsample(dense, finer).cloud.size(), config.max_points);
}

TEST(PointCloud, EmptyAndTinyCloudsAreReportedNotPadded) {
  const map::TsdfVolume empty;
  const CloudExtraction e = extract_cloud(empty);
  EXPECT_EQ(e.status, CloudStatus::TooSmall);
  EXPECT_TRUE(e.cloud.empty());

  CloudConfig config;
  config.min_points = 4000;
  config.max_points = 8000;
  config.min_leaf = 0.2;  // a few dozen leaves
  const CloudExtraction tiny = extract_cloud(fused_scene(AnalyticScene{}), config);
  EXPECT_EQ(tiny.status, CloudStatus::TooSmall);
  EXPECT_GT(tiny.cloud.size(), 0u);
  EXPECT_LT(tiny.cloud.size(), 200u);
}

TEST(PointCloud, RejectsConfigsThatCannotWork) {
  CloudConfig c;
  c.min_points = 5000;
  c.max_points = 100;
  EXPECT_THROW(c.validate("cfg"), InputError);
  c = CloudConfig{};
  c.min_leaf = 0.0;
  EXPECT_THROW(c.validate("cfg"), InputError);
  c = CloudConfig{};
  c.max_points = 0;
  c.min_points = 0;
  EXPECT_THROW(c.validate("cfg"), InputError);
}

TEST(PointCloud, TransformedMovesPointsAndNormals) {
  ColouredCloud c;
  c.points = {Vec3f(1, 0, 0)};
  c.normals = {Vec3f(0, 1, 0)};
  c.colours = {Vec3f(0.5f, 0.5f, 0.5f)};
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = Vec3(0, 0, 2);
  const ColouredCloud m = transformed(c, T);
  EXPECT_LT((m.points[0] - Vec3f(0, 1, 2)).norm(), 1e-6f);
  EXPECT_LT((m.normals[0] - Vec3f(-1, 0, 0)).norm(), 1e-6f);
  EXPECT_EQ(m.colours[0], c.colours[0]);
}

}  // namespace
}  // namespace fdslam::place
