#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "fdslam/eval/surface_distance.hpp"
#include "fdslam/io/ply.hpp"
#include "fdslam/sim/scene_mesh.hpp"
#include "test_data.hpp"

namespace fdslam::sim {
namespace {

const TriangleMesh& default_mesh() {
  static const TriangleMesh mesh = scene_mesh(make_default_scene(1));
  return mesh;
}

TEST(SceneMesh, WellFormed) {
  const TriangleMesh& m = default_mesh();
  ASSERT_GT(m.triangles.size(), 10000u);
  ASSERT_EQ(m.colours.size(), m.vertices.size());
  ASSERT_EQ(m.normals.size(), m.vertices.size());
  for (const auto& n : m.normals) ASSERT_NEAR(n.norm(), 1.0f, 1e-5f);
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(t[k] >= 0 && t[k] < static_cast<int>(m.vertices.size()));
    const Eigen::Vector3f a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const Eigen::Vector3f face = (b - a).cross(c - a);
    ASSERT_GT(face.norm(), 0.0f);
    // Counter-clockwise seen from the side the vertex normals point to.
    ASSERT_GT(face.dot(m.normals[t[0]] + m.normals[t[1]] + m.normals[t[2]]), 0.0f);
    const float longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    ASSERT_LT(longest, 0.075f);  // max_edge 0.05 m; a grid cell's diagonal is at most sqrt(2) times that
  }
}

TEST(SceneMesh, WithinHalfAMillimetreOfTheAnalyticSurface) {
  const Scene scene = make_default_scene(1);
  const TriangleMesh& m = default_mesh();
  for (const auto& v : m.vertices) ASSERT_LT(scene.distance(v.cast<double>()), 1e-6);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double worst = 0.0;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
               c = m.vertices[t[2]].cast<double>();
    const Vec3 samples[] = {(a + b + c) / 3.0, 0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a)};
    for (const Vec3& p : samples) worst = std::max(worst, scene.distance(p));
    double r1 = uniform(rng), r2 = uniform(rng);
    if (r1 + r2 > 1.0) r1 = 1.0 - r1, r2 = 1.0 - r2;
    worst = std::max(worst, scene.distance(a + r1 * (b - a) + r2 * (c - a)));
  }
  EXPECT_LT(worst, 0.5e-3);
  EXPECT_GT(worst, 0.1e-3);  // the tessellation is not needlessly fine
}

/// Exact distance from p to the mesh, over the triangles with a vertex within `radius` of p.
double local_mesh_distance(const TriangleMesh& m, const Vec3& p, double radius) {
  double best = 1e9;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
               c = m.vertices[t[2]].cast<double>();
    if ((a - p).norm() > radius && (b - p).norm() > radius && (c - p).norm() > radius) continue;
    best = std::min(best, (eval::closest_point_on_triangle(p, a, b, c) - p).norm());
  }
  return best;
}

TEST(SceneMesh, CoversTheCurvedSurfaces) {
  // The other direction: points of the analytic spheres and cylinders (sides and cap rims) are within
  // 0.5 mm of the mesh.
  const Scene scene = make_default_scene(1);
  const TriangleMesh& m = default_mesh();
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double worst = 0.0;
  for (const auto& placed : scene.spheres())
    for (int i = 0; i < 60; ++i) {
      const Sphere& s = placed.shape;
      const Vec3 p = s.centre + s.radius * Vec3(normal(rng), normal(rng), normal(rng)).normalized();
      worst = std::max(worst, local_mesh_distance(m, p, 0.1));
    }
  for (const auto& placed : scene.cylinders())
    for (int i = 0; i < 60; ++i) {
      const VerticalCylinder& c = placed.shape;
      const double phi = 2.0 * std::numbers::pi * uniform(rng);
      const double z = i % 3 == 0 ? c.z_max : c.z_min + (c.z_max - c.z_min) * uniform(rng);
      const Vec3 p(c.centre.x() + c.radius * std::cos(phi), c.centre.y() + c.radius * std::sin(phi), z);
      worst = std::max(worst, local_mesh_distance(m, p, 0.1));
    }
  EXPECT_LT(worst, 0.5e-3);
}

TEST(SceneMesh, SameGeometryForEverySeed) {
  const TriangleMesh other = scene_mesh(make_default_scene(9));
  ASSERT_EQ(other.vertices.size(), default_mesh().vertices.size());
  for (std::size_t i = 0; i < other.vertices.size(); i += 97)
    EXPECT_EQ(other.vertices[i], default_mesh().vertices[i]);
}

TEST(SceneMesh, PlyRoundTrip) {
  fdslam::testing::TempDir dir;
  io::write_ply(dir / "scene.ply", default_mesh());
  const TriangleMesh back = io::read_ply(dir / "scene.ply");
  ASSERT_EQ(back.vertices.size(), default_mesh().vertices.size());
  ASSERT_EQ(back.triangles.size(), default_mesh().triangles.size());
  ASSERT_EQ(back.colours.size(), default_mesh().colours.size());
  for (std::size_t i = 0; i < back.vertices.size(); i += 101) {
    EXPECT_EQ(back.vertices[i], default_mesh().vertices[i]);
    EXPECT_EQ(back.colours[i], default_mesh().colours[i]);
  }
  EXPECT_EQ(back.triangles.back(), default_mesh().triangles.back());
}

}  // namespace
}  // namespace fdslam::sim
