#include "fdslam/map/tsdf_volume.hpp"

#include <cassert>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "fdslam/core/cpu_features.hpp"
#include "fdslam/map/integrate_kernels.hpp"
#include "fdslam/map/integrate_simd.hpp"
#include "fdslam/map/sample_kernels.hpp"

namespace fdslam::map {

namespace {
/// Chunk of a block: 8^3 blocks.
BlockKey chunk_key(const Eigen::Vector3i& b) {
  return pack_block(b.x() >> kBlockShift, b.y() >> kBlockShift, b.z() >> kBlockShift);
}
}  // namespace

TsdfVolume::TsdfVolume(const TsdfConfig& config)
    : config_((config.validate("TSDF config"), config)),
      hash_(2 * static_cast<std::size_t>(config.initial_blocks)),
      chunk_hash_(64) {}

std::int32_t TsdfVolume::find_or_add(BlockKey key) {
  const auto [index, inserted] = hash_.insert(key, static_cast<std::int32_t>(pool_.size()));
  if (!inserted) return index;
  const Eigen::Vector3i coord = unpack_block(key);
  pool_.add(coord);
  stamp_.push_back(epoch_ - 1);
  surface_.push_back(0);
  crossing_.emplace_back();
  const auto [chunk, new_chunk] =
      chunk_hash_.insert(chunk_key(coord), static_cast<std::int32_t>(chunk_blocks_.size()));
  if (new_chunk) {
    chunk_blocks_.emplace_back();
    chunk_coords_.push_back(unpack_block(chunk_key(coord)));
  }
  chunk_blocks_[static_cast<std::size_t>(chunk)].push_back(index);
  return index;
}

std::vector<std::int32_t> TsdfVolume::allocate(const std::vector<std::vector<BlockKey>>& keys) {
  ++epoch_;
  std::vector<std::int32_t> touched;
  for (const auto& list : keys)
    for (const BlockKey key : list) {
      const std::int32_t i = find_or_add(key);
      if (stamp_[static_cast<std::size_t>(i)] == epoch_) continue;
      stamp_[static_cast<std::size_t>(i)] = epoch_;
      touched.push_back(i);
    }
  return touched;
}

std::vector<std::int32_t> TsdfVolume::write_blocks(const std::vector<std::vector<BlockKey>>& keys,
                                                   const BlockWrite& write, std::size_t grain) {
  const std::vector<std::int32_t> blocks = allocate(keys);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks.size(), grain), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i)
      write(pool_.block(blocks[i]), pool_.coord(blocks[i]), i);
    update_surface_flags(blocks, r.begin(), r.end());
  });
  return blocks;
}

bool TsdfVolume::uses_avx2() const {
  return config_.simd && cpu_has_avx2();
}

void TsdfVolume::update_surface_flags(const std::vector<std::int32_t>& blocks, std::size_t begin,
                                      std::size_t end) {
  const auto signs_of = uses_avx2() ? block_signs_avx2 : block_signs;
  for (std::size_t i = begin; i < end; ++i) {
    const auto b = static_cast<std::size_t>(blocks[i]);
    const BlockSigns signs = signs_of(pool_.block(blocks[i]));
    surface_[b] = has_negative(signs) ? 1 : 0;
    crossing_[b] = crossing_mask_of(signs);
  }
}

std::size_t TsdfVolume::memory_bytes() const {
  std::size_t chunk_bytes = chunk_hash_.memory_bytes() + chunk_coords_.capacity() * sizeof(Eigen::Vector3i);
  for (const auto& c : chunk_blocks_) chunk_bytes += sizeof(c) + c.capacity() * sizeof(std::int32_t);
  return pool_.memory_bytes() + hash_.memory_bytes() + stamp_.capacity() * sizeof(std::uint32_t) +
         surface_.capacity() + crossing_.capacity() * sizeof(CrossingMask) + chunk_bytes;
}

void TsdfVolume::clear() {
  hash_.clear();
  pool_.clear();
  stamp_.clear();
  surface_.clear();
  crossing_.clear();
  chunk_hash_.clear();
  chunk_blocks_.clear();
  chunk_coords_.clear();
}

VolumeView TsdfVolume::view() const {
  return {hash_.view(), pool_.view(), voxel_size(), 1.0f / voxel_size(), surface_.data()};
}

std::int32_t TsdfVolume::find_block(const Eigen::Vector3i& c) const {
  if (!block_in_key_range(c.x(), c.y(), c.z())) return -1;
  return hash_.find(pack_block(c.x(), c.y(), c.z()));
}

std::optional<VoxelSample> TsdfVolume::sample(const Vec3f& p_volume) const {
  const VolumeView vol = view();
  const Vec3f q = p_volume * vol.inv_voxel_size;
  constexpr float limit = float(kKeyOffset - 2) * kBlockSize;
  if (!q.allFinite() || q.cwiseAbs().maxCoeff() >= limit) return std::nullopt;
  BlockCache cache;
  TrilinearSample s;
  if (!sample_full(vol, {q.x(), q.y(), q.z()}, cache, s)) return std::nullopt;
  VoxelSample out;
  out.tsdf = s.tsdf;
  out.sdf = s.tsdf * truncation();
  out.weight = s.weight;
  out.colour = {s.colour.x, s.colour.y, s.colour.z};
  return out;
}

}  // namespace fdslam::map
