#pragma once
// Distances from query points to a triangle mesh (or to a point cloud when it has no triangles).
#include <cstdint>
#include <memory>
#include <vector>

#include "fdslam/core/triangle_mesh.hpp"
#include "fdslam/core/types.hpp"

namespace fdslam::eval {

/// Closest point to p on triangle (a, b, c) (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Points sampled uniformly by area on a mesh's triangles (deterministic for a seed), each with the index
/// of its triangle. A mesh without triangles yields its vertices.
struct SurfaceSamples {
  std::vector<Vec3> points;
  std::vector<std::int32_t> triangle;  ///< -1 for point-cloud vertices
};
SurfaceSamples sample_surface(const TriangleMesh& mesh, std::size_t count, std::uint32_t seed);

/// Exact point-to-surface distance: an axis-aligned bounding-box tree over the triangles, searched
/// branch-and-bound with exact point-triangle distances (a kd-tree over the vertices for a point cloud).
/// Thread-safety: `distance` is const and may be called concurrently. The mesh must outlive this object.
class SurfaceDistance {
 public:
  explicit SurfaceDistance(const TriangleMesh& mesh);
  ~SurfaceDistance();
  SurfaceDistance(const SurfaceDistance&) = delete;
  SurfaceDistance& operator=(const SurfaceDistance&) = delete;

  /// Distance in metres from p to the surface.
  double distance(const Vec3& p) const;
  /// Distances of many points, in parallel (TBB).
  std::vector<double> distances(const std::vector<Vec3>& points) const;

 private:
  struct TriangleTree;
  struct PointTree;
  std::unique_ptr<TriangleTree> triangles_;
  std::unique_ptr<PointTree> points_;
};

}  // namespace fdslam::eval
