#pragma once
// PLY (Stanford polygon file format) reading and writing for meshes and point clouds.
#include <string>

#include "fdslam/core/triangle_mesh.hpp"

namespace fdslam::io {

/// Writes `mesh` as binary little-endian PLY: element vertex with float x, y, z, then uchar red, green,
/// blue when the mesh has colours, then float nx, ny, nz when it has normals; element face with
/// 'property list uchar int vertex_indices' (omitted for a point cloud).
/// Throws InputError naming the file when it cannot be written, when colours / normals are neither empty
/// nor one per vertex, or when a triangle references a vertex that does not exist.
void write_ply(const std::string& path, const TriangleMesh& mesh);

/// Reads a PLY file in ascii, binary_little_endian or binary_big_endian format.
/// Vertex x, y, z may be of any numeric type; red, green, blue (uchar, or float in [0, 1]) and nx, ny, nz
/// are read when all three are present. Faces come from 'vertex_indices' (or 'vertex_index') lists of any
/// integer types; polygons with more than three corners are split into a triangle fan. Other properties
/// and elements, scalar or list, are skipped.
/// Throws InputError naming the file for a missing file, a bad header, an unsupported format, a truncated
/// or malformed body, or a face index out of range.
TriangleMesh read_ply(const std::string& path);

}  // namespace fdslam::io
