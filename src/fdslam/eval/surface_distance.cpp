#include "fdslam/eval/surface_distance.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <random>

#include <tbb/parallel_for.h>
#include <nanoflann.hpp>

namespace fdslam::eval {
namespace {

const Eigen::Vector3f& vertex_f(const TriangleMesh& mesh, int i) {
  return mesh.vertices[static_cast<std::size_t>(i)];
}

Vec3 vertex(const TriangleMesh& mesh, int i) {
  return vertex_f(mesh, i).cast<double>();
}

double triangle_area(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  return 0.5 *
         (vertex(mesh, t[1]) - vertex(mesh, t[0])).cross(vertex(mesh, t[2]) - vertex(mesh, t[0])).norm();
}

// Uniform point on a triangle from two uniform numbers (Osada et al. 2002, Eq. 1).
Vec3 point_on_triangle(const Vec3& a, const Vec3& b, const Vec3& c, double r1, double r2) {
  const double s = std::sqrt(r1);
  return (1.0 - s) * a + s * (1.0 - r2) * b + s * r2 * c;
}

SurfaceSamples cloud_samples(const TriangleMesh& mesh) {
  SurfaceSamples out;
  for (const auto& v : mesh.vertices) {
    out.points.push_back(v.cast<double>());
    out.triangle.push_back(-1);
  }
  return out;
}

struct SampleCloud {
  const std::vector<Vec3>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][static_cast<int>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

}  // namespace

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

SurfaceSamples sample_surface(const TriangleMesh& mesh, std::size_t count, std::uint32_t seed) {
  if (mesh.triangles.empty()) return cloud_samples(mesh);
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0.0;
  for (const auto& t : mesh.triangles) cumulative.push_back(total += triangle_area(mesh, t));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  SurfaceSamples out;
  out.points.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double pick = uniform(rng) * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), pick);
    const auto ti = static_cast<std::size_t>(std::min<std::ptrdiff_t>(
        it - cumulative.begin(), static_cast<std::ptrdiff_t>(cumulative.size() - 1)));
    const auto& t = mesh.triangles[ti];
    const double r1 = uniform(rng), r2 = uniform(rng);
    out.points.push_back(
        point_on_triangle(vertex(mesh, t[0]), vertex(mesh, t[1]), vertex(mesh, t[2]), r1, r2));
    out.triangle.push_back(static_cast<std::int32_t>(ti));
  }
  return out;
}

// Bounding-volume hierarchy over triangles: nodes hold a box and either two children or a range of
// triangle indices (leaves of at most kLeafSize). Corners and boxes are kept in float, as the mesh holds
// them (~60 bytes per triangle in all), and widened to double for every distance, so that results are
// those of double corners.
struct SurfaceDistance::TriangleTree {
  static constexpr std::size_t kLeafSize = 4;
  struct Node {
    Eigen::AlignedBox3f box;
    std::uint32_t first = 0, count = 0;  // leaf: range in order; inner: count == 0
    std::uint32_t left = 0, right = 0;
  };
  std::vector<Eigen::Vector3f> a, b, c;  // triangle corners, in tree order
  std::vector<Node> nodes;

  explicit TriangleTree(const TriangleMesh& mesh) {
    const std::size_t n = mesh.triangles.size();
    std::vector<std::uint32_t> order(n);
    {
      std::vector<Vec3> centroid(n);
      for (std::size_t i = 0; i < n; ++i) {
        order[i] = static_cast<std::uint32_t>(i);
        const auto& t = mesh.triangles[i];
        centroid[i] = (vertex(mesh, t[0]) + vertex(mesh, t[1]) + vertex(mesh, t[2])) / 3.0;
      }
      nodes.reserve(2 * n / kLeafSize + 1);
      build(mesh, order, centroid, 0, n);
    }
    a.reserve(n);
    b.reserve(n);
    c.reserve(n);
    for (const auto i : order) {
      const auto& t = mesh.triangles[i];
      a.push_back(vertex_f(mesh, t[0]));
      b.push_back(vertex_f(mesh, t[1]));
      c.push_back(vertex_f(mesh, t[2]));
    }
  }

  static double box_distance_sq(const Node& node, const Vec3& p) {
    return node.box.cast<double>().squaredExteriorDistance(p);
  }

  std::uint32_t build(const TriangleMesh& mesh, std::vector<std::uint32_t>& order,
                      const std::vector<Vec3>& centroid, std::size_t first, std::size_t last) {
    const auto id = static_cast<std::uint32_t>(nodes.size());
    nodes.emplace_back();
    Eigen::AlignedBox3f box;
    Eigen::AlignedBox3d centres;
    for (std::size_t k = first; k < last; ++k) {
      const auto& t = mesh.triangles[order[k]];
      for (int j = 0; j < 3; ++j) box.extend(vertex_f(mesh, t[j]));
      centres.extend(centroid[order[k]]);
    }
    nodes[id].box = box;
    if (last - first <= kLeafSize) {
      nodes[id].first = static_cast<std::uint32_t>(first);
      nodes[id].count = static_cast<std::uint32_t>(last - first);
      return id;
    }
    int axis = 0;
    centres.sizes().maxCoeff(&axis);
    const std::size_t mid = (first + last) / 2;
    std::nth_element(order.begin() + static_cast<std::ptrdiff_t>(first),
                     order.begin() + static_cast<std::ptrdiff_t>(mid),
                     order.begin() + static_cast<std::ptrdiff_t>(last),
                     [&](std::uint32_t l, std::uint32_t r) { return centroid[l][axis] < centroid[r][axis]; });
    const std::uint32_t left = build(mesh, order, centroid, first, mid);
    const std::uint32_t right = build(mesh, order, centroid, mid, last);
    nodes[id].left = left;
    nodes[id].right = right;
    return id;
  }

  // Depth-first, nearer child first, pruning boxes farther than the best squared distance so far.
  void search(const Vec3& p, std::uint32_t id, double& best_sq) const {
    const Node& node = nodes[id];
    if (node.count > 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k)
        best_sq = std::min(best_sq, (p - closest_point_on_triangle(p, a[k].cast<double>(),
                                                                   b[k].cast<double>(), c[k].cast<double>()))
                                        .squaredNorm());
      return;
    }
    const double dl = box_distance_sq(nodes[node.left], p);
    const double dr = box_distance_sq(nodes[node.right], p);
    const bool left_first = dl <= dr;
    const std::uint32_t near = left_first ? node.left : node.right, far = left_first ? node.right : node.left;
    if (std::min(dl, dr) < best_sq) search(p, near, best_sq);
    if (std::max(dl, dr) < best_sq) search(p, far, best_sq);
  }
};

struct SurfaceDistance::PointTree {
  using Tree =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, SampleCloud>, SampleCloud, 3>;
  std::vector<Vec3> points;
  SampleCloud cloud;
  Tree tree;
  explicit PointTree(std::vector<Vec3> p)
      : points(std::move(p)), cloud{&points}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {
    tree.buildIndex();
  }
};

SurfaceDistance::SurfaceDistance(const TriangleMesh& mesh) {
  assert(!mesh.vertices.empty());
  if (mesh.triangles.empty())
    points_ = std::make_unique<PointTree>(cloud_samples(mesh).points);
  else
    triangles_ = std::make_unique<TriangleTree>(mesh);
}

SurfaceDistance::~SurfaceDistance() = default;

double SurfaceDistance::distance(const Vec3& p) const {
  if (triangles_) {
    double best_sq = std::numeric_limits<double>::infinity();
    triangles_->search(p, 0, best_sq);
    return std::sqrt(best_sq);
  }
  std::uint32_t index = 0;  // nanoflann 1.4 indexes with uint32_t
  double sq = 0.0;
  points_->tree.knnSearch(p.data(), 1, &index, &sq);
  return std::sqrt(sq);
}

std::vector<double> SurfaceDistance::distances(const std::vector<Vec3>& points) const {
  std::vector<double> out(points.size());
  tbb::parallel_for(std::size_t{0}, points.size(), [&](std::size_t i) { out[i] = distance(points[i]); });
  return out;
}

}  // namespace fdslam::eval
