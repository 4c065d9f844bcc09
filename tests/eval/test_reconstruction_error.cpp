#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fdslam/core/error.hpp"
#include "fdslam/eval/reconstruction_error.hpp"
#include "fdslam/eval/surface_distance.hpp"

namespace fdslam::eval {
namespace {

// A square [0, size]^2 in the plane z = height, split into n x n cells of two triangles.
TriangleMesh grid_plane(double size, int n, double height) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.vertices.emplace_back(static_cast<float>(size * i / n), static_cast<float>(size * j / n),
                              static_cast<float>(height));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.triangles.emplace_back(a, b, d);
      m.triangles.emplace_back(a, d, c);
    }
  return m;
}

TEST(ClosestPointOnTriangle, AgreesWithDenseSearch) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p(2 * u(rng), 2 * u(rng), 2 * u(rng));
    const double exact = (p - closest_point_on_triangle(p, a, b, c)).norm();
    double brute = INFINITY;
    constexpr int N = 300;
    for (int i = 0; i <= N; ++i)
      for (int j = 0; i + j <= N; ++j) {
        const Vec3 q = a + (b - a) * (double(i) / N) + (c - a) * (double(j) / N);
        brute = std::min(brute, (p - q).norm());
      }
    EXPECT_LE(exact, brute + 1e-12);
    EXPECT_NEAR(exact, brute, 0.01 * ((b - a).norm() + (c - a).norm()));
  }
}

TEST(SurfaceDistance, ExactForPointsAboveAndBesideAPlane) {
  const auto plane = grid_plane(1.0, 4, 0.0);
  const SurfaceDistance d(plane);
  EXPECT_NEAR(d.distance(Vec3(0.3, 0.7, 0.05)), 0.05, 1e-6);
  EXPECT_NEAR(d.distance(Vec3(0.5, 0.5, -0.2)), 0.2, 1e-6);
  EXPECT_NEAR(d.distance(Vec3(1.3, 0.5, 0.4)), 0.5, 1e-6);  // beyond the edge: 0.3 sideways, 0.4 up
}

TEST(SurfaceDistance, TreeSearchEqualsBruteForceOnRandomTriangles) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  TriangleMesh soup;
  for (int t = 0; t < 500; ++t) {
    const Eigen::Vector3f centre(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k)
      soup.vertices.push_back(centre + 0.1f * Eigen::Vector3f(u(rng), u(rng), u(rng)));
    soup.triangles.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
  }
  const SurfaceDistance tree(soup);
  for (int q = 0; q < 300; ++q) {
    const Vec3 p(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng));
    double brute = INFINITY;
    for (const auto& t : soup.triangles) {
      const Vec3 a = soup.vertices[t[0]].cast<double>(), b = soup.vertices[t[1]].cast<double>(),
                 c = soup.vertices[t[2]].cast<double>();
      brute = std::min(brute, (p - closest_point_on_triangle(p, a, b, c)).norm());
    }
    EXPECT_DOUBLE_EQ(tree.distance(p), brute);
  }
}

TEST(Reconstruction, ShiftedCopyHasKnownAccuracyAndCompleteness) {
  const auto gt = grid_plane(1.0, 8, 0.0);
  ReconstructionConfig config;
  config.samples = 20000;
  const auto same = evaluate_reconstruction(gt, gt, config);
  EXPECT_LT(same.accuracy.max, 1e-6);
  EXPECT_DOUBLE_EQ(same.completeness, 1.0);

  const auto shifted = evaluate_reconstruction(grid_plane(1.0, 8, 0.004), gt, config);
  EXPECT_NEAR(shifted.accuracy.mean, 0.004, 1e-6);
  EXPECT_NEAR(shifted.accuracy.median, 0.004, 1e-6);
  EXPECT_DOUBLE_EQ(shifted.completeness, 1.0);

  // Half of the ground truth missing: completeness ~0.5 (2 cm threshold, strips beyond it are uncovered).
  auto half = grid_plane(1.0, 8, 0.0);
  for (auto& v : half.vertices) v.x() *= 0.5f;
  const auto partial = evaluate_reconstruction(half, gt, config);
  EXPECT_LT(partial.accuracy.max, 1e-6);
  EXPECT_NEAR(partial.completeness, 0.52, 0.02);
}

TEST(Reconstruction, PointCloudReconstructionAndEmptyInputs) {
  const auto gt = grid_plane(1.0, 2, 0.0);
  TriangleMesh cloud;
  for (int i = 0; i < 100; ++i) cloud.vertices.emplace_back(0.01f * i, 0.5f, 0.01f);
  ReconstructionConfig config;
  config.samples = 5000;
  const auto r = evaluate_reconstruction(cloud, gt, config);
  EXPECT_NEAR(r.accuracy.mean, 0.01, 1e-6);
  EXPECT_LT(r.completeness, 0.1);
  EXPECT_THROW(evaluate_reconstruction(TriangleMesh{}, gt, config), InputError);
  EXPECT_THROW(evaluate_reconstruction(gt, cloud, config), InputError);
}

}  // namespace
}  // namespace fdslam::eval
