#pragma once
// Mesh simplification for viewing (the report's 3-D view): vertex clustering on a regular grid.
#include <cstddef>

#include "fdslam/core/triangle_mesh.hpp"

namespace fdslam::report {

/// The mesh with the vertices in each cubic cell of `cell` metres merged into their mean position and
/// colour; triangles whose corners fall into fewer than three cells are dropped, and so are repeats.
/// Normals are not kept. `cell` must be positive.
TriangleMesh cluster_vertices(const TriangleMesh& mesh, double cell);

/// cluster_vertices with the smallest cell that leaves at most `max_triangles` (the cell grows by 1.25x
/// from a third of the median edge length); the mesh itself when it is small enough already.
TriangleMesh decimate(const TriangleMesh& mesh, std::size_t max_triangles);

}  // namespace fdslam::report
