#pragma once
// Per-block kernels of marching-cubes extraction over a gathered neighbourhood of voxels.
#include <cstdint>

#include "fdslam/map/kernel_types.hpp"

namespace fdslam::map {

/// The voxels of a block and a one-voxel border (local coordinates -1..8, plus 9 for the gradient at the
/// far end of edges leaving the block); unallocated neighbours read as unobserved.
struct Neighbourhood {
  static constexpr int kEdge = kBlockSize + 3;  ///< local coordinates -1 .. 9
  Voxel v[kEdge * kEdge * kEdge];

  const Voxel& at(int x, int y, int z) const { return v[(x + 1) + kEdge * ((y + 1) + kEdge * (z + 1))]; }
  Voxel& at(int x, int y, int z) { return v[(x + 1) + kEdge * ((y + 1) + kEdge * (z + 1))]; }
};

/// Central-difference TSDF gradient at local voxel (x, y, z) (one-sided where a neighbour is unobserved),
/// in tsdf units per voxel.
inline Float3 voxel_gradient(const Neighbourhood& n, int x, int y, int z) {
  float g[3];
  const int p[3] = {x, y, z};
  for (int a = 0; a < 3; ++a) {
    int lo[3] = {p[0], p[1], p[2]}, hi[3] = {p[0], p[1], p[2]};
    lo[a] -= 1;
    hi[a] += 1;
    const Voxel& c = n.at(x, y, z);
    const Voxel& m = n.at(lo[0], lo[1], lo[2]);
    const Voxel& q = n.at(hi[0], hi[1], hi[2]);
    const float fc = decode_tsdf(c.tsdf);
    if (m.weight && q.weight)
      g[a] = 0.5f * (decode_tsdf(q.tsdf) - decode_tsdf(m.tsdf));
    else if (q.weight)
      g[a] = decode_tsdf(q.tsdf) - fc;
    else if (m.weight)
      g[a] = fc - decode_tsdf(m.tsdf);
    else
      g[a] = 0.0f;
  }
  return {g[0], g[1], g[2]};
}

/// A zero crossing on a voxel edge: position (voxel units, local to the block), colour, unnormalised normal.
struct EdgeVertex {
  Float3 q;
  Float3 colour;
  Float3 normal;
};

/// The crossing on the edge from local voxel (x, y, z) along `axis`, when both ends are observed and the sign
/// (tsdf < 0) differs: linear interpolation t = F_a / (F_a - F_b).
inline bool edge_vertex(const Neighbourhood& n, int x, int y, int z, int axis, EdgeVertex& out) {
  const int bx = x + (axis == 0), by = y + (axis == 1), bz = z + (axis == 2);
  const Voxel& a = n.at(x, y, z);
  const Voxel& b = n.at(bx, by, bz);
  if (!a.weight || !b.weight || (a.tsdf < 0) == (b.tsdf < 0)) return false;
  const float fa = decode_tsdf(a.tsdf), fb = decode_tsdf(b.tsdf);
  const float t = fa / (fa - fb);
  const Float3 pa{float(x), float(y), float(z)}, pb{float(bx), float(by), float(bz)};
  out.q = pa + t * (pb - pa);
  out.colour = (1.0f - t) * Float3{float(a.r), float(a.g), float(a.b)} +
               t * Float3{float(b.r), float(b.g), float(b.b)};
  out.normal = (1.0f - t) * voxel_gradient(n, x, y, z) + t * voxel_gradient(n, bx, by, bz);
  return true;
}

/// Marching-cubes pattern of the cell with minimum local corner (x, y, z): bit c set when corner c is inside;
/// -1 when a corner is unobserved.
inline int cell_pattern(const Neighbourhood& n, int x, int y, int z) {
  int pattern = 0;
  for (int c = 0; c < 8; ++c) {
    const Voxel& v = n.at(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1));
    if (!v.weight) return -1;
    if (v.tsdf < 0) pattern |= 1 << c;
  }
  return pattern;
}

}  // namespace fdslam::map
