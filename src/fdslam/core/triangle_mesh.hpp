#pragma once
// A plain triangle mesh; a point cloud is a mesh without triangles. Units: metres.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace fdslam {

struct TriangleMesh {
  using Colour = Eigen::Matrix<std::uint8_t, 3, 1>;  ///< RGB, 0..255

  std::vector<Eigen::Vector3f> vertices;
  std::vector<Colour> colours;             ///< optional: empty or one per vertex
  std::vector<Eigen::Vector3f> normals;    ///< optional: empty or one (unit) per vertex
  std::vector<Eigen::Vector3i> triangles;  ///< vertex indices, counter-clockwise seen from the front

  bool has_colours() const { return !colours.empty(); }
  bool has_normals() const { return !normals.empty(); }
  bool is_point_cloud() const { return triangles.empty(); }
};

}  // namespace fdslam
