#pragma once
// Storage of voxel blocks in pages of 256 blocks (1 MiB): growing never moves a block (pointers stay valid,
// no copy spike on growth), and an index reaches its block with one shift and one mask.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "fdslam/map/voxel.hpp"

namespace fdslam::map {

inline constexpr int kPageShift = 8;
inline constexpr int kPageBlocks = 1 << kPageShift;

/// Read-only view of the pool for kernels (voxels are written through TsdfVolume only).
struct PoolView {
  VoxelBlock* const* pages = nullptr;
  const VoxelBlock* block(std::int32_t i) const { return pages[i >> kPageShift] + (i & (kPageBlocks - 1)); }
};

class BlockPool {
 public:
  /// Appends a zeroed (unobserved) block with the given block coordinates; returns its index.
  std::int32_t add(const Eigen::Vector3i& coord);
  void clear();

  std::size_t size() const { return coords_.size(); }
  VoxelBlock& block(std::int32_t i) {
    return page_ptrs_[std::size_t(i >> kPageShift)][i & (kPageBlocks - 1)];
  }
  const VoxelBlock& block(std::int32_t i) const { return *view().block(i); }
  const Eigen::Vector3i& coord(std::int32_t i) const { return coords_[static_cast<std::size_t>(i)]; }
  PoolView view() const { return {page_ptrs_.data()}; }
  /// Bytes held: whole pages plus the coordinate array.
  std::size_t memory_bytes() const;

 private:
  std::vector<std::unique_ptr<VoxelBlock[]>> pages_;
  std::vector<VoxelBlock*> page_ptrs_;
  std::vector<Eigen::Vector3i> coords_;
};

}  // namespace fdslam::map
