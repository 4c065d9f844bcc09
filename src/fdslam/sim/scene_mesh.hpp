#pragma once
// The ground-truth surface of a Scene as a triangle mesh (for reconstruction evaluation and viewing).
#include "fdslam/core/triangle_mesh.hpp"
#include "fdslam/sim/scene.hpp"

namespace fdslam::sim {

struct SceneMeshOptions {
  /// Largest distance (m) between the mesh and the analytic surface of the curved primitives (spheres,
  /// cylinders), both ways; planar faces are exact.
  double max_error = 0.4e-3;
  /// Largest triangle edge (m) on planar faces and cylinder sides, so even a vertex-based comparison is
  /// meaningful.
  double max_edge = 0.05;
};

/// All surfaces of the scene: the room's walls, floor and ceiling (normals into the room), boxes, spheres and
/// cylinders (normals outward), with per-vertex normals and shaded colours. Box faces lying on a room wall,
/// floor or ceiling (never visible) are left out.
TriangleMesh scene_mesh(const Scene& scene, const SceneMeshOptions& options = {});

}  // namespace fdslam::sim
