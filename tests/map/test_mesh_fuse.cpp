#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fdslam/io/ply.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "map_test_util.hpp"
#include "test_data.hpp"

namespace fdslam::map {
namespace {

using testing::AnalyticScene;
using testing::look_at;
using testing::render;
using testing::small_camera;

Pose view(const AnalyticScene& scene, double angle) {
  return look_at(scene.centre + Vec3(std::sin(angle), 0.15 * std::cos(3.0 * angle), -std::cos(angle)),
                 scene.centre);
}

void integrate_views(const AnalyticScene& scene, TsdfVolume& volume) {
  const PinholeCamera camera = small_camera(320, 240);
  for (int i = 0; i < 7; ++i) {
    const Pose T = view(scene, -0.6 + 0.2 * i);
    const auto f = render(scene, camera, T);
    volume.integrate(f.depth, f.colour, camera, T);
  }
}

/// A sphere of radius 0.2 m at the origin written voxel by voxel into the blocks `keys` name, in that order.
TsdfVolume sphere_in_blocks(const std::vector<BlockKey>& keys) {
  TsdfVolume volume;
  const float vs = volume.voxel_size(), truncation = static_cast<float>(volume.config().truncation);
  volume.write_blocks({keys}, [&](VoxelBlock& block, const Eigen::Vector3i& b, std::size_t) {
    for (int z = 0; z < kBlockSize; ++z)
      for (int y = 0; y < kBlockSize; ++y)
        for (int x = 0; x < kBlockSize; ++x) {
          const Eigen::Vector3f p = vs * (kBlockSize * b + Eigen::Vector3i(x, y, z)).cast<float>();
          Voxel& v = block.voxels[voxel_index(x, y, z)];
          v.tsdf = encode_tsdf(std::clamp((p.norm() - 0.2f) / truncation, -1.0f, 1.0f));
          v.weight = static_cast<std::uint16_t>(kWeightScale);
          v.r = static_cast<std::uint8_t>(100 + x), v.g = static_cast<std::uint8_t>(100 + y),
          v.b = static_cast<std::uint8_t>(100 + z);
        }
  });
  return volume;
}

TEST(Mesh, TheMeshDoesNotDependOnTheOrderItsBlocksWereAllocatedIn) {
  std::vector<BlockKey> keys;
  for (int z = -4; z < 4; ++z)
    for (int y = -4; y < 4; ++y)
      for (int x = -4; x < 4; ++x) keys.push_back(pack_block(x, y, z));
  std::vector<BlockKey> shuffled = keys;
  std::reverse(shuffled.begin(), shuffled.end());
  std::swap(shuffled[3], shuffled[200]);
  const TsdfVolume a = sphere_in_blocks(keys), b = sphere_in_blocks(shuffled);
  ASSERT_NE(a.pool().coord(0), b.pool().coord(0)) << "the two pools must hold the blocks in other orders";
  const TriangleMesh ma = a.extract_mesh(), mb = b.extract_mesh();
  ASSERT_GT(ma.triangles.size(), 1000u);
  EXPECT_TRUE(ma.vertices == mb.vertices);
  EXPECT_TRUE(ma.triangles == mb.triangles);
  EXPECT_TRUE(ma.colours == mb.colours);
  EXPECT_TRUE(ma.normals == mb.normals);
}

/// Outward unit normal of the true surface nearest to p.
Vec3 true_normal(const AnalyticScene& scene, const Vec3& p) {
  const double sphere = (p - scene.centre).norm() - scene.radius;
  const double plane = scene.plane_normal.dot(p) - scene.plane_offset;
  return std::abs(sphere) < std::abs(plane) ? Vec3((p - scene.centre).normalized()) : scene.plane_normal;
}

TEST(Mesh, VerticesLieOnTheSurfaceAndTrianglesFaceOutward) {
  const AnalyticScene scene;
  TsdfVolume volume;
  integrate_views(scene, volume);
  const TriangleMesh mesh = volume.extract_mesh();
  ASSERT_GT(mesh.triangles.size(), 1000u);
  ASSERT_EQ(mesh.colours.size(), mesh.vertices.size());
  ASSERT_EQ(mesh.normals.size(), mesh.vertices.size());
  const double voxel = volume.voxel_size();
  std::vector<double> d;
  for (const auto& v : mesh.vertices) d.push_back(std::abs(scene.signed_distance(v.cast<double>())));
  std::sort(d.begin(), d.end());
  double sum = 0.0;
  for (const double x : d) sum += x;
  EXPECT_LT(sum / d.size(), 0.1 * voxel);
  // The worst vertices sit where the projective TSDF is biased (silhouettes seen at grazing angles).
  EXPECT_LT(d[static_cast<std::size_t>(0.99 * (d.size() - 1))], 0.5 * voxel);
  EXPECT_LT(d.back(), 1.0 * voxel);
  int outward = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    outward += n.cast<double>().dot(true_normal(scene, ((a + b + c) / 3.0f).cast<double>())) > 0.0;
  }
  EXPECT_GT(outward, 0.99 * mesh.triangles.size());
  // Shared vertices: a closed-ish manifold mesh has ~2 triangles per vertex, a soup 1/3.
  EXPECT_GT(double(mesh.triangles.size()) / mesh.vertices.size(), 1.5);
  const auto& colour = mesh.colours[mesh.vertices.size() / 2];
  EXPECT_NEAR(colour[0], 200, 1);
  EXPECT_NEAR(colour[1], 100, 1);
}

TEST(Mesh, WritesAsPly) {
  const AnalyticScene scene;
  TsdfVolume volume;
  integrate_views(scene, volume);
  const TriangleMesh mesh = volume.extract_mesh();
  fdslam::testing::TempDir dir;
  io::write_ply(dir / "mesh.ply", mesh);
  const TriangleMesh back = io::read_ply(dir / "mesh.ply");
  EXPECT_EQ(back.vertices.size(), mesh.vertices.size());
  EXPECT_EQ(back.triangles.size(), mesh.triangles.size());
}

TEST(PointCloud, ZeroCrossingsWithNormalsAndColours) {
  const AnalyticScene scene;
  TsdfVolume volume;
  integrate_views(scene, volume);
  const TriangleMesh cloud = volume.extract_point_cloud();
  ASSERT_TRUE(cloud.is_point_cloud());
  ASSERT_GT(cloud.vertices.size(), 1000u);
  int good = 0;
  double sum = 0.0;
  for (std::size_t i = 0; i < cloud.vertices.size(); ++i) {
    const Vec3 p = cloud.vertices[i].cast<double>();
    sum += std::abs(scene.signed_distance(p));
    good += cloud.normals[i].cast<double>().dot(true_normal(scene, p)) > std::cos(10.0 * M_PI / 180.0);
  }
  EXPECT_LT(sum / cloud.vertices.size(), 0.1 * volume.voxel_size());
  EXPECT_GT(good, 0.95 * cloud.vertices.size());
}

/// Median and 99th (or given) percentile of |depth_a - depth_b| over pixels valid in both; `both` counts
/// them.
std::pair<double, double> depth_agreement(const SurfaceImage& a, const SurfaceImage& b, int& both,
                                          int& only_a, double q = 0.99) {
  std::vector<double> d;
  both = only_a = 0;
  for (int v = 0; v < a.points.rows; ++v)
    for (int u = 0; u < a.points.cols; ++u) {
      if (!a.valid(u, v)) continue;
      if (!b.valid(u, v)) {
        ++only_a;
        continue;
      }
      ++both;
      d.push_back(std::abs(a.points.at<cv::Vec3f>(v, u)[2] - b.points.at<cv::Vec3f>(v, u)[2]));
    }
  std::sort(d.begin(), d.end());
  if (d.empty()) return {1e9, 1e9};
  return {d[d.size() / 2], d[static_cast<std::size_t>(q * (d.size() - 1))]};
}

TEST(FuseInto, IdentityReproducesTheSource) {
  const AnalyticScene scene;
  TsdfVolume source;
  integrate_views(scene, source);
  TsdfVolume target;
  fuse_into(target, source, Pose::Identity());
  const PinholeCamera camera = small_camera(160, 120);
  const Pose T = view(scene, 0.1);
  int both = 0, only = 0;
  const auto [median, p99] =
      depth_agreement(source.raycast(camera, T), target.raycast(camera, T), both, only);
  EXPECT_LT(only, 0.01 * both);
  EXPECT_LT(median, 1e-4);
  EXPECT_LT(p99, 0.1 * source.voxel_size());
}

TEST(FuseInto, KnownRotationReproducesTheSurface) {
  const AnalyticScene scene;
  TsdfVolume source;
  integrate_views(scene, source);
  TsdfVolume target;
  Pose T_target_source = Pose::Identity();
  T_target_source.linear() = Eigen::AngleAxisd(0.5, Vec3(0.3, 1.0, 0.2).normalized()).toRotationMatrix();
  T_target_source.translation() = Vec3(0.123, -0.456, 0.0789);
  fuse_into(target, source, T_target_source);
  const PinholeCamera camera = small_camera(160, 120);
  const Pose T_source_camera = view(scene, 0.1);
  int both = 0, only = 0;
  // Resampling a rotated grid moves the rim of the observed region by up to a voxel, which changes a few
  // rays grazing the sphere's silhouette (sphere vs plane behind): checked at the 95th percentile.
  const auto [median, p95] =
      depth_agreement(source.raycast(camera, T_source_camera),
                      target.raycast(camera, T_target_source * T_source_camera), both, only, 0.95);
  EXPECT_GT(both, 1000);
  EXPECT_LT(only, 0.02 * both);
  EXPECT_LT(median, 0.2 * source.voxel_size());
  EXPECT_LT(p95, 1.0 * source.voxel_size());
  // Fusing the same source twice keeps the surface and adds weight (capped).
  fuse_into(target, source, T_target_source);
  const auto s = target.sample((T_target_source * (scene.centre - Vec3(0, 0, scene.radius))).cast<float>());
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->sdf, 0.0, 0.3 * source.voxel_size());
  EXPECT_LE(s->weight, target.config().max_weight);
}

TEST(Volume, MemoryAndBlockCounts) {
  const AnalyticScene scene;
  TsdfVolume volume;
  EXPECT_EQ(volume.num_blocks(), 0u);
  integrate_views(scene, volume);
  EXPECT_GT(volume.num_blocks(), 0u);
  EXPECT_GE(volume.memory_bytes(), volume.num_blocks() * TsdfVolume::kBytesPerBlock);
  EXPECT_LT(volume.memory_bytes(), volume.num_blocks() * TsdfVolume::kBytesPerBlock * 2 + (1u << 20));
  volume.clear();
  EXPECT_EQ(volume.num_blocks(), 0u);
}

}  // namespace
}  // namespace fdslam::map
