// Marching cubes over all blocks (parallel): pass 1 computes the vertex of every crossed voxel edge, owned by
// the block of the edge's lower voxel; pass 2 emits triangles referencing those shared vertices, across block
// borders through the neighbours' vertex tables; unused vertices are dropped at the end.
#include <algorithm>
#include <memory>
#include <numeric>
#include <tuple>

#include <tbb/parallel_for.h>

#include "fdslam/map/mc_tables.hpp"
#include "fdslam/map/mesh_kernels.hpp"
#include "fdslam/map/tsdf_volume.hpp"

namespace fdslam::map {

namespace {

/// The vertices one block owns; edge id = voxel_index(x, y, z) * 3 + axis, ascending.
struct BlockVertices {
  std::vector<std::uint16_t> edge;
  std::vector<EdgeVertex> vertex;

  int find(int edge_id) const {
    const auto it = std::lower_bound(edge.begin(), edge.end(), edge_id);
    return it != edge.end() && *it == edge_id ? static_cast<int>(it - edge.begin()) : -1;
  }
};

void gather(const TsdfVolume& volume, const Eigen::Vector3i& b, Neighbourhood& n) {
  const VoxelBlock* around[27];
  for (int i = 0; i < 27; ++i) {
    const std::int32_t k = volume.find_block(b + Eigen::Vector3i(i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1));
    around[i] = k < 0 ? nullptr : &volume.pool().block(k);
  }
  const auto offset = [](int c) { return c < 0 ? 0 : (c < kBlockSize ? 1 : 2); };
  for (int z = -1; z <= kBlockSize + 1; ++z)
    for (int y = -1; y <= kBlockSize + 1; ++y)
      for (int x = -1; x <= kBlockSize + 1; ++x) {
        const VoxelBlock* blk = around[offset(x) + 3 * offset(y) + 9 * offset(z)];
        n.at(x, y, z) =
            blk ? blk->voxels[voxel_index(x & kBlockMask, y & kBlockMask, z & kBlockMask)] : Voxel{};
      }
}

void block_vertices(const Neighbourhood& n, BlockVertices& out) {
  EdgeVertex ev;
  for (int z = 0; z < kBlockSize; ++z)
    for (int y = 0; y < kBlockSize; ++y)
      for (int x = 0; x < kBlockSize; ++x)
        for (int axis = 0; axis < 3; ++axis)
          if (edge_vertex(n, x, y, z, axis, ev)) {
            out.edge.push_back(static_cast<std::uint16_t>(voxel_index(x, y, z) * 3 + axis));
            out.vertex.push_back(ev);
          }
}

struct Pass1 {
  std::vector<BlockVertices> vertices;  ///< per block index
  std::vector<std::size_t> offset;      ///< global index of each block's first vertex
};

Pass1 compute_vertices(const TsdfVolume& volume) {
  Pass1 p;
  const std::size_t n = volume.num_blocks();
  p.vertices.resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4), [&](const auto& r) {
    auto nb = std::make_unique<Neighbourhood>();
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      gather(volume, volume.pool().coord(static_cast<std::int32_t>(i)), *nb);
      block_vertices(*nb, p.vertices[i]);
    }
  });
  p.offset.resize(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) p.offset[i + 1] = p.offset[i] + p.vertices[i].vertex.size();
  return p;
}

/// Global index of the vertex on cube edge e of the cell at local (x, y, z) of block b, or -1.
long edge_index(const TsdfVolume& volume, const Pass1& p, const McTables& t, const Eigen::Vector3i& b,
                std::int32_t self, int x, int y, int z, int e) {
  const int c = t.edge_corner[e][0];
  int l[3] = {x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1)};
  Eigen::Vector3i owner = b;
  for (int a = 0; a < 3; ++a)
    if (l[a] == kBlockSize) {
      owner[a] += 1;
      l[a] = 0;
    }
  const std::int32_t k = owner == b ? self : volume.find_block(owner);
  if (k < 0) return -1;
  const int local =
      p.vertices[static_cast<std::size_t>(k)].find(voxel_index(l[0], l[1], l[2]) * 3 + t.edge_axis[e]);
  return local < 0 ? -1 : static_cast<long>(p.offset[static_cast<std::size_t>(k)]) + local;
}

void block_triangles(const TsdfVolume& volume, const Pass1& p, std::int32_t self, const Neighbourhood& n,
                     std::vector<Eigen::Vector3i>& out) {
  const McTables& t = marching_cubes_tables();
  const Eigen::Vector3i& b = volume.pool().coord(self);
  for (int z = 0; z < kBlockSize; ++z)
    for (int y = 0; y < kBlockSize; ++y)
      for (int x = 0; x < kBlockSize; ++x) {
        const int pattern = cell_pattern(n, x, y, z);
        if (pattern <= 0 || pattern == 255) continue;
        for (const std::int8_t* e = t.triangles[pattern]; *e >= 0; e += 3) {
          long idx[3];
          for (int k = 0; k < 3; ++k) idx[k] = edge_index(volume, p, t, b, self, x, y, z, e[k]);
          if (idx[0] >= 0 && idx[1] >= 0 && idx[2] >= 0)
            out.emplace_back(int(idx[0]), int(idx[1]), int(idx[2]));
        }
      }
}

void reserve_vertices(std::size_t n, TriangleMesh& mesh) {
  mesh.vertices.reserve(n);
  mesh.colours.reserve(n);
  mesh.normals.reserve(n);
}

/// Appends vertex v (block-local voxel units) of block b to the mesh in metres.
void append_vertex(const EdgeVertex& v, const Eigen::Vector3i& b, float s, TriangleMesh& mesh) {
  const Eigen::Vector3f origin = (b * kBlockSize).cast<float>();
  mesh.vertices.push_back((origin + Eigen::Vector3f(v.q.x, v.q.y, v.q.z)) * s);
  mesh.colours.push_back({to_u8(std::clamp(v.colour.x, 0.0f, 255.0f)),
                          to_u8(std::clamp(v.colour.y, 0.0f, 255.0f)),
                          to_u8(std::clamp(v.colour.z, 0.0f, 255.0f))});
  const Eigen::Vector3f nrm(v.normal.x, v.normal.y, v.normal.z);
  const float len = nrm.norm();
  mesh.normals.push_back(len > 0.0f ? Eigen::Vector3f(nrm / len) : Eigen::Vector3f::UnitZ());
}

/// The block indices by block coordinate (z, then y, then x). The pool holds blocks in the order they were
/// allocated, which parallel integration and fusion leave to thread timing.
std::vector<std::size_t> coordinate_order(const TsdfVolume& volume) {
  std::vector<std::size_t> order(volume.num_blocks());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto key = [&](std::size_t i) {
    const Eigen::Vector3i& c = volume.pool().coord(static_cast<std::int32_t>(i));
    return std::tuple(c.z(), c.y(), c.x());
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  return order;
}

}  // namespace

TriangleMesh TsdfVolume::extract_point_cloud() const {
  const Pass1 p = compute_vertices(*this);
  TriangleMesh cloud;
  reserve_vertices(p.offset.back(), cloud);
  for (std::size_t i = 0; i < p.vertices.size(); ++i)
    for (const EdgeVertex& v : p.vertices[i].vertex)
      append_vertex(v, pool_.coord(static_cast<std::int32_t>(i)), voxel_size(), cloud);
  return cloud;
}

TriangleMesh TsdfVolume::extract_mesh() const {
  const Pass1 p = compute_vertices(*this);
  std::vector<std::vector<Eigen::Vector3i>> triangles(num_blocks());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, num_blocks(), 4), [&](const auto& r) {
    auto nb = std::make_unique<Neighbourhood>();
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      const auto self = static_cast<std::int32_t>(i);
      gather(*this, pool_.coord(self), *nb);
      block_triangles(*this, p, self, *nb, triangles[i]);
    }
  });
  // Keep only vertices some triangle uses, renumbered in order.
  std::vector<int> remap(p.offset.back(), -1);
  std::size_t used = 0, num_triangles = 0;
  for (const auto& list : triangles) {
    num_triangles += list.size();
    for (const auto& tri : list)
      for (int k = 0; k < 3; ++k) {
        int& r = remap[static_cast<std::size_t>(tri[k])];
        used += r < 0 ? 1 : 0;
        r = 0;
      }
  }
  TriangleMesh mesh;  // sized up front: no growth copies of a multi-million-triangle mesh
  reserve_vertices(used, mesh);
  mesh.triangles.reserve(num_triangles);
  // Vertices and triangles block by block in coordinate order: the same voxels give the same mesh, whatever
  // order their blocks were allocated in.
  const std::vector<std::size_t> order = coordinate_order(*this);
  for (const std::size_t i : order)
    for (std::size_t j = 0; j < p.vertices[i].vertex.size(); ++j) {
      int& r = remap[p.offset[i] + j];
      if (r < 0) continue;
      r = static_cast<int>(mesh.vertices.size());
      append_vertex(p.vertices[i].vertex[j], pool_.coord(static_cast<std::int32_t>(i)), voxel_size(), mesh);
    }
  for (const std::size_t i : order)
    for (const auto& tri : triangles[i])
      mesh.triangles.emplace_back(remap[std::size_t(tri[0])], remap[std::size_t(tri[1])],
                                  remap[std::size_t(tri[2])]);
  return mesh;
}

}  // namespace fdslam::map
