#include "fdslam/report/mesh_decimation.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

namespace fdslam::report {
namespace {

struct CellHash {
  std::size_t operator()(const Eigen::Vector3i& c) const {
    return std::size_t(c.x()) * 73856093u ^ std::size_t(c.y()) * 19349663u ^ std::size_t(c.z()) * 83492791u;
  }
};

struct TriangleHash {
  std::size_t operator()(const std::array<int, 3>& t) const {
    return std::size_t(t[0]) * 2654435761u ^ std::size_t(t[1]) * 40503u ^ std::size_t(t[2]);
  }
};

/// The triangle's corners rotated so that the smallest index comes first (orientation kept).
std::array<int, 3> canonical(int a, int b, int c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

}  // namespace

TriangleMesh cluster_vertices(const TriangleMesh& mesh, double cell) {
  assert(cell > 0.0);
  const bool colours = mesh.has_colours();
  std::unordered_map<Eigen::Vector3i, int, CellHash> index_of;
  std::vector<int> cluster(mesh.vertices.size());
  std::vector<Eigen::Vector3d> sum;
  std::vector<Eigen::Vector3d> colour_sum;
  std::vector<int> count;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3i c = (mesh.vertices[i].cast<double>() / cell).array().floor().cast<int>();
    const auto [it, added] = index_of.try_emplace(c, int(sum.size()));
    if (added) {
      sum.emplace_back(Eigen::Vector3d::Zero());
      colour_sum.emplace_back(Eigen::Vector3d::Zero());
      count.push_back(0);
    }
    cluster[i] = it->second;
    sum[std::size_t(it->second)] += mesh.vertices[i].cast<double>();
    if (colours) colour_sum[std::size_t(it->second)] += mesh.colours[i].cast<double>();
    ++count[std::size_t(it->second)];
  }
  TriangleMesh out;
  out.vertices.reserve(sum.size());
  for (std::size_t k = 0; k < sum.size(); ++k) {
    out.vertices.push_back((sum[k] / count[k]).cast<float>());
    if (colours)
      out.colours.push_back((colour_sum[k] / count[k]).array().round().cast<std::uint8_t>().matrix());
  }
  std::unordered_set<std::array<int, 3>, TriangleHash> seen;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int a = cluster[std::size_t(t.x())], b = cluster[std::size_t(t.y())],
              c = cluster[std::size_t(t.z())];
    if (a == b || b == c || a == c) continue;
    if (seen.insert(canonical(a, b, c)).second) out.triangles.emplace_back(a, b, c);
  }
  return out;
}

TriangleMesh decimate(const TriangleMesh& mesh, std::size_t max_triangles) {
  if (mesh.triangles.size() <= max_triangles) return mesh;
  std::vector<float> edges;
  edges.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles)
    edges.push_back((mesh.vertices[std::size_t(t.x())] - mesh.vertices[std::size_t(t.y())]).norm());
  std::nth_element(edges.begin(), edges.begin() + std::ptrdiff_t(edges.size() / 2), edges.end());
  double cell = std::max(1e-6, double(edges[edges.size() / 2]) / 3.0);
  for (;;) {
    TriangleMesh out = cluster_vertices(mesh, cell);
    if (out.triangles.size() <= max_triangles) return out;
    cell *= 1.25;
  }
}

}  // namespace fdslam::report
