#pragma once
// An AVX2 version of integrate_block (integrate_kernels.hpp) for x86-64 CPUs that have it, chosen at run
// time so the default build stays portable. It computes exactly what the scalar kernel computes, bit for bit
// (the same IEEE operations in the same order, no FMA), eight voxels of a block row at a time; the scalar
// kernel stays the reference and the one other back-ends share.
#include "fdslam/core/cpu_features.hpp"
#include "fdslam/map/integrate_kernels.hpp"

namespace fdslam::map {

/// integrate_block with AVX2. Precondition: cpu_has_avx2().
void integrate_block_avx2(VoxelBlock& block, int bx, int by, int bz, const IntegrateParams& ip,
                          const FrameView& f);

/// block_signs with AVX2 (the same bits). Precondition: cpu_has_avx2().
BlockSigns block_signs_avx2(const VoxelBlock& block);

}  // namespace fdslam::map
