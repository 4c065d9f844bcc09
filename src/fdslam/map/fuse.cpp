// Global fusion: one TSDF volume into another at a relative pose (sub-maps -> global map).
#include <cassert>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/map/integrate_kernels.hpp"
#include "fdslam/map/key_collector.hpp"
#include "fdslam/map/sample_kernels.hpp"
#include "fdslam/map/tsdf_volume.hpp"

namespace fdslam::map {

namespace {

/// Emits the target blocks of the 2x2x2 target voxels around each observed source voxel of block b mapped
/// into the target (T: source metres -> target voxel units). Every target voxel whose warped centre has 8
/// observed source neighbours is among them (when the voxel sizes are equal).
void emit_target_blocks(const VoxelBlock& block, const Eigen::Vector3i& b, const RigidF& T, float s,
                        KeyCollector& emit) {
  const BlockAxes axes = block_axes(b.x(), b.y(), b.z(), s, T);
  const Voxel* v = block.voxels;
  for (int z = 0; z < kBlockSize; ++z)
    for (int y = 0; y < kBlockSize; ++y)
      for (int x = 0; x < kBlockSize; ++x, ++v) {
        if (!v->weight) continue;
        const Float3 q = axes.at(x, y, z);
        const int gx = floor_int(q.x), gy = floor_int(q.y), gz = floor_int(q.z);
        for (int bz = block_of(gz); bz <= block_of(gz + 1); ++bz)
          for (int by = block_of(gy); by <= block_of(gy + 1); ++by)
            for (int bx = block_of(gx); bx <= block_of(gx + 1); ++bx) emit(pack_block(bx, by, bz));
      }
}

struct FuseParams {
  RigidF T_source_target;  ///< target metres -> source voxel units
  float target_voxel_size = 0.01f;
  float tsdf_scale = 1.0f;  ///< source truncation / target truncation
  float max_weight = 64.0f * kWeightScale;
};

/// Fuses the source's trilinear sample at each voxel centre of target block b (weighted average, Eq. 11-12).
/// Unobserved source corners are left out of the interpolation (weights renormalised, at least half the
/// trilinear weight observed), so the rim of the observed region is kept.
void fuse_block(VoxelBlock& block, const Eigen::Vector3i& b, const VolumeView& source, const FuseParams& fp) {
  const BlockAxes axes = block_axes(b.x(), b.y(), b.z(), fp.target_voxel_size, fp.T_source_target);
  BlockCache cache;
  Voxel* v = block.voxels;
  for (int z = 0; z < kBlockSize; ++z)
    for (int y = 0; y < kBlockSize; ++y)
      for (int x = 0; x < kBlockSize; ++x, ++v) {
        TrilinearSample smp;
        if (!sample_observed(source, axes.at(x, y, z), cache, 0.5f, smp)) continue;
        const float tsdf = std::clamp(smp.tsdf * fp.tsdf_scale, -1.0f, 1.0f);
        fuse_voxel(*v, tsdf, smp.weight * kWeightScale, smp.colour, true, fp.max_weight);
      }
}

RigidF scaled(const Pose& T, double scale) {
  RigidF r = to_rigid_f(T);
  for (float& x : r.r) x *= static_cast<float>(scale);
  for (float& x : r.t) x *= static_cast<float>(scale);
  return r;
}

}  // namespace

void fuse_into(TsdfVolume& target, const TsdfVolume& source, const Pose& T_target_source) {
  assert(&target != &source);
  if (!is_finite(T_target_source)) throw InputError("fuse_into: T_target_source is not finite");
  const RigidF to_target = scaled(T_target_source, 1.0 / target.voxel_size());
  tbb::enumerable_thread_specific<KeyCollector> collectors;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, source.num_blocks(), 4), [&](const auto& r) {
    KeyCollector& emit = collectors.local();
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      const auto k = static_cast<std::int32_t>(i);
      emit_target_blocks(source.pool().block(k), source.pool().coord(k), to_target, source.voxel_size(),
                         emit);
    }
  });
  std::vector<std::vector<BlockKey>> keys;
  for (auto& c : collectors) keys.push_back(std::move(c.keys));

  FuseParams fp;
  fp.T_source_target = scaled(T_target_source.inverse(), 1.0 / source.voxel_size());
  fp.target_voxel_size = target.voxel_size();
  fp.tsdf_scale = source.truncation() / target.truncation();
  fp.max_weight = static_cast<float>(target.config().max_weight) * kWeightScale;
  const VolumeView src = source.view();
  target.write_blocks(
      keys,
      [&](VoxelBlock& block, const Eigen::Vector3i& coord, std::size_t) {
        fuse_block(block, coord, src, fp);
      },
      4);
}

}  // namespace fdslam::map
