#include "fdslam/map/integrate_simd.hpp"

#include <cassert>

#include "fdslam/core/cpu_features.hpp"

#ifdef FDSLAM_HAVE_AVX2_KERNEL
#include <immintrin.h>
#endif

namespace fdslam::map {

#ifdef FDSLAM_HAVE_AVX2_KERNEL

namespace {

/// Per-block constants of integrate_voxel, broadcast to eight lanes.
struct Lanes {
  __m256 fx, fy, cx, cy, u_hi, v_hi, u_clamp_hi, v_clamp_hi, half, minus_half, one, z_min, min_depth,
      max_depth, mu, minus_mu, weight, max_weight, tsdf_scale, inv_tsdf_scale, weight_near;
  __m256i stride, tsdf_one;
  int weight_power;
};

__attribute__((target("avx2"))) Lanes lanes_of(const IntegrateParams& ip, const FrameView& f) {
  Lanes l;
  l.fx = _mm256_set1_ps(ip.camera.fx);
  l.fy = _mm256_set1_ps(ip.camera.fy);
  l.cx = _mm256_set1_ps(ip.camera.cx);
  l.cy = _mm256_set1_ps(ip.camera.cy);
  l.u_hi = _mm256_set1_ps(ip.camera.width - 0.5f);
  l.v_hi = _mm256_set1_ps(ip.camera.height - 0.5f);
  l.u_clamp_hi = _mm256_set1_ps(ip.camera.width - 0.75f);
  l.v_clamp_hi = _mm256_set1_ps(ip.camera.height - 0.75f);
  l.half = _mm256_set1_ps(0.5f);
  l.one = _mm256_set1_ps(1.0f);
  l.z_min = _mm256_set1_ps(1e-3f);
  l.min_depth = _mm256_set1_ps(ip.min_depth);
  l.max_depth = _mm256_set1_ps(ip.max_depth);
  l.mu = _mm256_set1_ps(ip.truncation);
  l.minus_mu = _mm256_set1_ps(-ip.truncation);
  l.weight = _mm256_set1_ps(kWeightScale);
  l.max_weight = _mm256_set1_ps(ip.max_weight);
  l.weight_near = _mm256_set1_ps(ip.weight_near);
  l.weight_power = ip.weight_power;
  l.tsdf_scale = _mm256_set1_ps(kTsdfScale);
  l.inv_tsdf_scale = _mm256_set1_ps(1.0f / kTsdfScale);
  l.minus_half = _mm256_set1_ps(-0.5f);
  l.stride = _mm256_set1_epi32(f.depth_stride);
  l.tsdf_one = _mm256_set1_epi32(encode_tsdf(1.0f));
  return l;
}

/// observation_weight of eight depths (lanes of invalid depth are not used).
__attribute__((target("avx2"))) __m256 observation_weights(__m256 d, const Lanes& l) {
  if (l.weight_power == 0) return l.weight;
  const __m256 r = _mm256_min_ps(l.one, _mm256_div_ps(l.weight_near, d));
  __m256 w = r;
  for (int k = 1; k < l.weight_power; ++k) w = _mm256_mul_ps(w, r);
  return _mm256_mul_ps(l.weight, w);
}

/// What the colour update of a lane needs after the vector part.
struct RowState {
  alignas(32) float w_old[8], inv[8], weight[8];
  alignas(32) int ui[8], vi[8];
};

/// integrate_voxel for the eight voxels v[0..7] at x = p.x[i] (one block row), written as its vector
/// equivalent: each line mirrors a line of integrate_voxel / fuse_voxel. Returns the lanes whose colour
/// must still be fused (a bit per lane), with `state` filled for them.
__attribute__((target("avx2"))) int integrate_row(Voxel* v, __m256 px, __m256 py, __m256 pz, const Lanes& l,
                                                  const FrameView& f, bool has_colour, RowState& state) {
  const __m256 z = _mm256_max_ps(pz, l.z_min);
  const __m256 inv_z = _mm256_div_ps(l.one, z);
  const __m256 u = _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(l.fx, px), inv_z), l.cx);
  const __m256 w = _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(l.fy, py), inv_z), l.cy);
  __m256 in_image = _mm256_cmp_ps(pz, l.z_min, _CMP_GT_OQ);
  in_image = _mm256_and_ps(in_image, _mm256_cmp_ps(u, l.minus_half, _CMP_GE_OQ));
  in_image = _mm256_and_ps(in_image, _mm256_cmp_ps(w, l.minus_half, _CMP_GE_OQ));
  in_image = _mm256_and_ps(in_image, _mm256_cmp_ps(u, l.u_hi, _CMP_LT_OQ));
  in_image = _mm256_and_ps(in_image, _mm256_cmp_ps(w, l.v_hi, _CMP_LT_OQ));
  const __m256i ui =
      _mm256_cvttps_epi32(_mm256_add_ps(_mm256_min_ps(_mm256_max_ps(u, l.minus_half), l.u_clamp_hi), l.half));
  const __m256i vi =
      _mm256_cvttps_epi32(_mm256_add_ps(_mm256_min_ps(_mm256_max_ps(w, l.minus_half), l.v_clamp_hi), l.half));
  const __m256i pixel = _mm256_add_epi32(_mm256_mullo_epi32(vi, l.stride), ui);
  const __m256 d = _mm256_i32gather_ps(f.depth, pixel, 4);  // clamped: every lane reads the image
  const __m256 sdf = _mm256_sub_ps(d, z);
  const __m256 band = _mm256_cmp_ps(sdf, l.mu, _CMP_LT_OQ);
  const __m256 weight = observation_weights(d, l);

  // Voxels as 32-bit words: even = tsdf | weight << 16, odd = r | g << 8 | b << 16.
  const __m256i to_planar = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  const __m256i a =
      _mm256_permutevar8x32_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(v)), to_planar);
  const __m256i b =
      _mm256_permutevar8x32_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(v + 4)), to_planar);
  const __m256i tw = _mm256_permute2x128_si256(a, b, 0x20);
  const __m256i rgb = _mm256_permute2x128_si256(a, b, 0x31);
  const __m256i t_old = _mm256_srai_epi32(_mm256_slli_epi32(tw, 16), 16);
  const __m256 w_old = _mm256_cvtepi32_ps(_mm256_srli_epi32(tw, 16));
  const __m256 saturated = _mm256_and_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(t_old, l.tsdf_one)),
                                         _mm256_cmp_ps(w_old, l.max_weight, _CMP_GE_OQ));
  __m256 update = _mm256_and_ps(in_image, _mm256_cmp_ps(d, l.min_depth, _CMP_GE_OQ));
  update = _mm256_and_ps(update, _mm256_cmp_ps(d, l.max_depth, _CMP_LE_OQ));
  update = _mm256_and_ps(update, _mm256_cmp_ps(sdf, l.minus_mu, _CMP_GE_OQ));
  update = _mm256_and_ps(
      update, _mm256_or_ps(band, _mm256_xor_ps(saturated, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))));
  const int update_bits = _mm256_movemask_ps(update);
  if (!update_bits) return 0;

  // fuse_voxel: F = (W F_old + w f) / (W + w), W' = min(W + w, W_max).
  const __m256 tsdf = _mm256_blendv_ps(l.one, _mm256_div_ps(sdf, l.mu), band);
  const __m256 inv = _mm256_div_ps(l.one, _mm256_add_ps(w_old, weight));
  const __m256 t_dec = _mm256_mul_ps(_mm256_cvtepi32_ps(t_old), l.inv_tsdf_scale);
  const __m256 fused =
      _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(w_old, t_dec), _mm256_mul_ps(weight, tsdf)), inv);
  const __m256 rounding =
      _mm256_blendv_ps(l.minus_half, l.half, _mm256_cmp_ps(fused, _mm256_setzero_ps(), _CMP_GE_OQ));
  const __m256i t_new = _mm256_cvttps_epi32(_mm256_add_ps(_mm256_mul_ps(fused, l.tsdf_scale), rounding));
  const __m256i w_new =
      _mm256_cvttps_epi32(_mm256_add_ps(_mm256_min_ps(_mm256_add_ps(w_old, weight), l.max_weight), l.half));
  const __m256i tw_new =
      _mm256_or_si256(_mm256_and_si256(t_new, _mm256_set1_epi32(0xFFFF)), _mm256_slli_epi32(w_new, 16));
  const __m256i tw_out =
      _mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(tw), _mm256_castsi256_ps(tw_new), update));
  const __m256i to_interleaved = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
  _mm256_storeu_si256(
      reinterpret_cast<__m256i*>(v),
      _mm256_permutevar8x32_epi32(_mm256_permute2x128_si256(tw_out, rgb, 0x20), to_interleaved));
  _mm256_storeu_si256(
      reinterpret_cast<__m256i*>(v + 4),
      _mm256_permutevar8x32_epi32(_mm256_permute2x128_si256(tw_out, rgb, 0x31), to_interleaved));
  if (!has_colour) return 0;
  const int colour_bits = update_bits & _mm256_movemask_ps(band);
  if (colour_bits) {
    _mm256_store_ps(state.w_old, w_old);
    _mm256_store_ps(state.inv, inv);
    _mm256_store_ps(state.weight, weight);
    _mm256_store_si256(reinterpret_cast<__m256i*>(state.ui), ui);
    _mm256_store_si256(reinterpret_cast<__m256i*>(state.vi), vi);
  }
  return colour_bits;
}

/// The colour part of fuse_voxel for the lanes in `bits` (scalar: a sixth of the voxels on RedKitchen).
void fuse_row_colour(Voxel* v, int bits, const RowState& s, const FrameView& f) {
  for (int i = 0; i < 8; ++i)
    if (bits & (1 << i)) fuse_colour(v[i], pixel_rgb(f, s.ui[i], s.vi[i]), s.w_old[i], s.weight[i], s.inv[i]);
}

}  // namespace

__attribute__((target("avx2"))) void integrate_block_avx2(VoxelBlock& block, int bx, int by, int bz,
                                                          const IntegrateParams& ip, const FrameView& f) {
  static_assert(kBlockSize == 8 && sizeof(Voxel) == 8, "one block row is eight 8-byte voxels");
  assert(cpu_has_avx2());
  // The same camera-frame voxel centres as integrate_block: row + float(x) * dx.
  const BlockAxes axes = block_axes(bx, by, bz, ip.voxel_size, ip.T_camera_volume);
  const Float3 dx = axes.dx;
  const __m256 xs = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 ox = _mm256_mul_ps(xs, _mm256_set1_ps(dx.x)), oy = _mm256_mul_ps(xs, _mm256_set1_ps(dx.y)),
               oz = _mm256_mul_ps(xs, _mm256_set1_ps(dx.z));
  const Lanes l = lanes_of(ip, f);
  const bool has_colour = f.rgb != nullptr;
  RowState state;
  Voxel* v = block.voxels;
  for (int z = 0; z < kBlockSize; ++z)
    for (int y = 0; y < kBlockSize; ++y, v += kBlockSize) {
      const Float3 row = axes.row(y, z);
      const int colour_bits =
          integrate_row(v, _mm256_add_ps(_mm256_set1_ps(row.x), ox), _mm256_add_ps(_mm256_set1_ps(row.y), oy),
                        _mm256_add_ps(_mm256_set1_ps(row.z), oz), l, f, has_colour, state);
      if (colour_bits) fuse_row_colour(v, colour_bits, state, f);
    }
}

__attribute__((target("avx2"))) BlockSigns block_signs_avx2(const VoxelBlock& block) {
  assert(cpu_has_avx2());
  const __m256i to_planar = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  BlockSigns s;
  const Voxel* v = block.voxels;
  for (int row = 0; row < kBlockSize * kBlockSize; ++row, v += kBlockSize) {
    const __m256i a =
        _mm256_permutevar8x32_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(v)), to_planar);
    const __m256i b =
        _mm256_permutevar8x32_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(v + 4)), to_planar);
    const __m256i tw = _mm256_permute2x128_si256(a, b, 0x20);  // lane x: tsdf (low 16) | weight (high 16)
    const __m256i tsdf = _mm256_srai_epi32(_mm256_slli_epi32(tw, 16), 16);
    const __m256i unobserved = _mm256_cmpeq_epi32(_mm256_srli_epi32(tw, 16), _mm256_setzero_si256());
    const __m256i positive = _mm256_cmpgt_epi32(tsdf, _mm256_setzero_si256());
    const unsigned observed =
        ~static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(unobserved))) & 0xFFu;
    const unsigned pos = static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(positive)));
    s.positive[row] = static_cast<std::uint8_t>(observed & pos);
    s.negative[row] = static_cast<std::uint8_t>(observed & ~pos);
  }
  return s;
}

#else  // no AVX2 kernel on this platform

void integrate_block_avx2(VoxelBlock& block, int bx, int by, int bz, const IntegrateParams& ip,
                          const FrameView& f) {
  assert(false && "integrate_block_avx2 without AVX2");
  integrate_block(block, bx, by, bz, ip, f);
}

BlockSigns block_signs_avx2(const VoxelBlock& block) {
  assert(false && "block_signs_avx2 without AVX2");
  return block_signs(block);
}

#endif

}  // namespace fdslam::map
