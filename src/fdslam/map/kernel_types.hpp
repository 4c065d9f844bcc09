#pragma once
// Plain data shared by the per-voxel kernels (no Eigen, no STL containers, no virtual calls), so a CUDA
// backend can compile the same kernels later; the float math types come from core/kernel_math.hpp.
#include <cstdint>

#include "fdslam/core/kernel_math.hpp"
#include "fdslam/map/block_hash.hpp"
#include "fdslam/map/block_pool.hpp"

namespace fdslam::map {

using kernels::CameraF;
using kernels::dot;
using kernels::Float3;
using kernels::RigidF;

/// floor(x) as int without a libm call (|x| < 2^31).
inline int floor_int(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i) ? 1 : 0);
}
inline int ceil_int(float x) {
  return -floor_int(-x);
}

/// The voxel centres of block (bx, by, bz) mapped by T: voxel (x, y, z) sits at p0 + x dx + y dy + z dz
/// (voxel centres at g * voxel_size, g = 8 b + (x, y, z)); kernels step through them incrementally.
struct BlockAxes {
  Float3 p0, dx, dy, dz;
  /// Voxel (0, y, z): the start of row (y, z).
  Float3 row(int y, int z) const { return p0 + float(y) * dy + float(z) * dz; }
  Float3 at(int x, int y, int z) const { return p0 + float(x) * dx + float(y) * dy + float(z) * dz; }
};
inline BlockAxes block_axes(int bx, int by, int bz, float voxel_size, const RigidF& T) {
  const float s = voxel_size;
  const Float3 origin{float(bx * kBlockSize) * s, float(by * kBlockSize) * s, float(bz * kBlockSize) * s};
  return {T.apply(origin), s * T.column(0), s * T.column(1), s * T.column(2)};
}

/// The volume as kernels see it: table + pool + voxel size.
struct VolumeView {
  HashView hash;
  PoolView pool;
  float voxel_size = 0.01f;
  float inv_voxel_size = 100.0f;
  const std::uint8_t* surface = nullptr;  ///< per block: 1 when it may hold a zero crossing (has_surface)
};

/// Recently looked-up blocks (kernels keep one per thread / row to skip repeated hash probes): eight entries
/// indexed by the parities of the block coordinates, so the 2x2x2 blocks around any cell corner, which a
/// trilinear sample at a block border needs, are cached together.
struct BlockCache {
  struct Entry {
    BlockKey key = kEmptyKey;
    const VoxelBlock* block = nullptr;
    std::int32_t index = -1;
  };
  Entry entry[8];
  std::int32_t index = -1;  ///< pool index of the block the last find_block returned (-1: none)
};

/// Block (bx, by, bz) or nullptr when unallocated. The coordinates must be in key range.
inline const VoxelBlock* find_block(const VolumeView& vol, int bx, int by, int bz, BlockCache& cache) {
  const BlockKey key = pack_block(bx, by, bz);
  BlockCache::Entry& e = cache.entry[(bx & 1) | ((by & 1) << 1) | ((bz & 1) << 2)];
  if (e.key != key) {
    e.key = key;
    e.index = vol.hash.find(key);
    e.block = e.index < 0 ? nullptr : vol.pool.block(e.index);
  }
  cache.index = e.index;
  return e.block;
}

}  // namespace fdslam::map
