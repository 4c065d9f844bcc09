#include "fdslam/map/raycast_simd.hpp"

#include <cassert>
#include <climits>
#include <cstdint>

#include "fdslam/core/cpu_features.hpp"

#ifdef FDSLAM_HAVE_AVX2_KERNEL
#include <immintrin.h>
#endif

namespace fdslam::map {

#ifdef FDSLAM_HAVE_AVX2_KERNEL

namespace {

/// With this many lanes or fewer still marching, the packet stops and the scalar loop finishes them.
constexpr int kMinMarchingLanes = 2;

#define FDSLAM_AVX2 __attribute__((target("avx2")))

/// The eight lanes' rays, one register per component.
struct RayLanes {
  __m256 ox, oy, oz;  // Ray::o_nearest
  __m256 dx, dy, dz;
  __m256 z_per_voxel, eps, unobserved_step, z_end;
};

/// The block each lane's nearest voxel was last found in, and what the march needs of it.
struct BlockLanes {
  // INT_MIN: nothing looked up yet (a block coordinate g >> 3 never is).
  alignas(32) int bx[kPacketLanes] = {INT_MIN, INT_MIN, INT_MIN, INT_MIN, INT_MIN, INT_MIN, INT_MIN, INT_MIN};
  alignas(32) int by[kPacketLanes] = {}, bz[kPacketLanes] = {};
  alignas(32) int missing[kPacketLanes] = {};  // -1: unallocated
  alignas(32) int surface[kPacketLanes] = {};  // -1: has_surface
  alignas(32) std::uintptr_t block[kPacketLanes] = {};
};

FDSLAM_AVX2 RayLanes ray_lanes(const RaycastParams& rp, const Ray rays[kPacketLanes],
                               const float z_end[kPacketLanes]) {
  alignas(32) float c[10][kPacketLanes];
  for (int i = 0; i < kPacketLanes; ++i) {
    const Ray& r = rays[i];
    const float v[10] = {r.o_nearest.x, r.o_nearest.y, r.o_nearest.z,
                         r.d.x,         r.d.y,         r.d.z,
                         r.z_per_voxel, r.eps,         0.5f * rp.truncation_voxels * r.z_per_voxel,
                         z_end[i]};
    for (int k = 0; k < 10; ++k) c[k][i] = v[k];
  }
  return {_mm256_load_ps(c[0]), _mm256_load_ps(c[1]), _mm256_load_ps(c[2]), _mm256_load_ps(c[3]),
          _mm256_load_ps(c[4]), _mm256_load_ps(c[5]), _mm256_load_ps(c[6]), _mm256_load_ps(c[7]),
          _mm256_load_ps(c[8]), _mm256_load_ps(c[9])};
}

/// floor_int on eight lanes: truncate, then one less where that rounded up.
FDSLAM_AVX2 __m256i floor_lanes(__m256 x) {
  const __m256i t = _mm256_cvttps_epi32(x);
  const __m256 up = _mm256_cmp_ps(x, _mm256_cvtepi32_ps(t), _CMP_LT_OQ);
  return _mm256_add_epi32(t, _mm256_castps_si256(up));
}

/// One axis of box_exit_z: (8 b + (d > 0 ? hi : lo) - o) / d, or 1e30 where d == 0.
FDSLAM_AVX2 __m256 axis_exit(__m256i b, __m256 o, __m256 d, __m256 lo, __m256 hi) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 pos = _mm256_cmp_ps(d, zero, _CMP_GT_OQ), neg = _mm256_cmp_ps(d, zero, _CMP_LT_OQ);
  const __m256 face =
      _mm256_add_ps(_mm256_cvtepi32_ps(_mm256_slli_epi32(b, kBlockShift)), _mm256_blendv_ps(lo, hi, pos));
  const __m256 t = _mm256_div_ps(_mm256_sub_ps(face, o), d);
  return _mm256_blendv_ps(_mm256_set1_ps(1e30f), t, _mm256_or_ps(pos, neg));
}

/// Looks up the blocks of the lanes in `lanes` (bit mask) whose block changed (scalar find_block, the
/// thread's cache).
FDSLAM_AVX2 void look_up(const VolumeView& vol, __m256i bx, __m256i by, __m256i bz, int lanes,
                         BlockCache& cache, BlockLanes& b) {
  alignas(32) int x[kPacketLanes], y[kPacketLanes], z[kPacketLanes];
  _mm256_store_si256(reinterpret_cast<__m256i*>(x), bx);
  _mm256_store_si256(reinterpret_cast<__m256i*>(y), by);
  _mm256_store_si256(reinterpret_cast<__m256i*>(z), bz);
  for (int m = lanes; m; m &= m - 1) {
    const int i = __builtin_ctz(static_cast<unsigned>(m));
    const VoxelBlock* block = find_block(vol, x[i], y[i], z[i], cache);
    b.bx[i] = x[i];
    b.by[i] = y[i];
    b.bz[i] = z[i];
    b.missing[i] = block ? 0 : -1;
    b.surface[i] = block && vol.surface[cache.index] ? -1 : 0;
    b.block[i] = reinterpret_cast<std::uintptr_t>(block);
  }
}

FDSLAM_AVX2 __m256i load_lanes(const int* p) {
  return _mm256_load_si256(reinterpret_cast<const __m256i*>(p));
}

/// The first 4 bytes (tsdf, weight) of voxel `index` of each lane's block, in the lanes of `mask`.
FDSLAM_AVX2 __m128i gather_half(const std::uintptr_t* block, __m128i index, __m128i mask) {
  const __m256i base = _mm256_load_si256(reinterpret_cast<const __m256i*>(block));
  const __m256i addr = _mm256_add_epi64(base, _mm256_slli_epi64(_mm256_cvtepi32_epi64(index), 3));
  return _mm256_mask_i64gather_epi32(_mm_setzero_si128(), static_cast<const int*>(nullptr), addr, mask, 1);
}

FDSLAM_AVX2 __m256i gather_voxels(const BlockLanes& b, __m256i index, __m256i mask) {
  const __m128i lo = gather_half(b.block, _mm256_castsi256_si128(index), _mm256_castsi256_si128(mask));
  const __m128i hi =
      gather_half(b.block + 4, _mm256_extracti128_si256(index, 1), _mm256_extracti128_si256(mask, 1));
  return _mm256_set_m128i(hi, lo);
}

/// The raw int16 TSDF (tsdf | weight << 16 words) as float.
FDSLAM_AVX2 __m256 raw_tsdf(__m256i word) {
  return _mm256_cvtepi32_ps(_mm256_srai_epi32(_mm256_slli_epi32(word, 16), 16));
}

/// Lanes whose weight is not 0.
FDSLAM_AVX2 __m256i observed(__m256i word) {
  return _mm256_xor_si256(_mm256_cmpeq_epi32(_mm256_srli_epi32(word, 16), _mm256_setzero_si256()),
                          _mm256_set1_epi32(-1));
}

FDSLAM_AVX2 __m256i in_interior(__m256i local) {  // 1 <= local < kBlockMask
  return _mm256_and_si256(_mm256_cmpgt_epi32(local, _mm256_setzero_si256()),
                          _mm256_cmpgt_epi32(_mm256_set1_epi32(kBlockMask), local));
}

}  // namespace

// The loop body of raycast_ray on eight lanes: every lane takes one of its branches per iteration
// (unallocated block, block without a crossing, unobserved voxel, positive voxel, or stop at a negative one),
// computed for all lanes and blended by the branch masks.
FDSLAM_AVX2 void march_packet_avx2(const VolumeView& vol, const RaycastParams& rp,
                                   const Ray rays[kPacketLanes], const float z_end[kPacketLanes],
                                   BlockCache& cache, MarchState states[kPacketLanes],
                                   bool resume[kPacketLanes]) {
  const RayLanes r = ray_lanes(rp, rays, z_end);
  alignas(32) float z0[kPacketLanes], zp0[kPacketLanes];
  alignas(32) int pp0[kPacketLanes];
  for (int i = 0; i < kPacketLanes; ++i) {
    z0[i] = states[i].z;
    zp0[i] = states[i].z_prev;
    pp0[i] = states[i].prev_positive ? -1 : 0;
  }
  __m256 z = _mm256_load_ps(z0), z_prev = _mm256_load_ps(zp0);
  __m256i prev_positive = load_lanes(pp0);
  const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps();
  const __m256 step_factor = _mm256_set1_ps(rp.step_factor), mu = _mm256_set1_ps(rp.truncation_voxels);
  const __m256 inv_scale = _mm256_set1_ps(1.0f / kTsdfScale);
  const __m256i mask7 = _mm256_set1_epi32(kBlockMask);
  BlockLanes b;
  __m256i marching = _mm256_castps_si256(_mm256_cmp_ps(z, r.z_end, _CMP_LE_OQ));
  __m256i stopped = _mm256_setzero_si256();  // lanes at a negative voxel
  while (__builtin_popcount(static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(marching)))) >
         kMinMarchingLanes) {
    const __m256 qx = _mm256_add_ps(r.ox, _mm256_mul_ps(z, r.dx));
    const __m256 qy = _mm256_add_ps(r.oy, _mm256_mul_ps(z, r.dy));
    const __m256 qz = _mm256_add_ps(r.oz, _mm256_mul_ps(z, r.dz));
    const __m256i gx = floor_lanes(qx), gy = floor_lanes(qy), gz = floor_lanes(qz);
    const __m256i bx = _mm256_srai_epi32(gx, kBlockShift), by = _mm256_srai_epi32(gy, kBlockShift),
                  bz = _mm256_srai_epi32(gz, kBlockShift);
    const __m256i same = _mm256_and_si256(
        _mm256_and_si256(_mm256_cmpeq_epi32(bx, load_lanes(b.bx)), _mm256_cmpeq_epi32(by, load_lanes(b.by))),
        _mm256_cmpeq_epi32(bz, load_lanes(b.bz)));
    const int changed = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_andnot_si256(same, marching)));
    if (changed) look_up(vol, bx, by, bz, changed, cache, b);
    const __m256i missing = _mm256_and_si256(marching, load_lanes(b.missing));
    const __m256i present = _mm256_andnot_si256(missing, marching);
    const __m256i lx = _mm256_and_si256(gx, mask7), ly = _mm256_and_si256(gy, mask7),
                  lz = _mm256_and_si256(gz, mask7);
    const __m256i interior =
        _mm256_and_si256(_mm256_and_si256(in_interior(lx), in_interior(ly)), in_interior(lz));
    const __m256i empty = _mm256_and_si256(_mm256_andnot_si256(load_lanes(b.surface), present), interior);
    const __m256i read = _mm256_andnot_si256(empty, present);
    const __m256i index = _mm256_add_epi32(
        lx, _mm256_slli_epi32(_mm256_add_epi32(ly, _mm256_slli_epi32(lz, kBlockShift)), kBlockShift));
    const __m256i word = gather_voxels(b, index, read);
    const __m256i seen = _mm256_and_si256(read, observed(word));
    const __m256i unobserved = _mm256_andnot_si256(seen, read);
    const __m256 f = _mm256_mul_ps(raw_tsdf(word), inv_scale);  // decode_tsdf
    const __m256i negative = _mm256_and_si256(seen, _mm256_castps_si256(_mm256_cmp_ps(f, zero, _CMP_LE_OQ)));
    const __m256i positive = _mm256_andnot_si256(negative, seen);
    // Box exits (raycast_ray: unallocated blocks to their exit, blocks without a crossing to their last
    // layer).
    const __m256 lo = _mm256_blendv_ps(one, zero, _mm256_castsi256_ps(missing));
    const __m256 hi = _mm256_blendv_ps(_mm256_set1_ps(float(kBlockMask)), _mm256_set1_ps(float(kBlockSize)),
                                       _mm256_castsi256_ps(missing));
    const __m256 exit =
        _mm256_min_ps(_mm256_min_ps(_mm256_min_ps(_mm256_set1_ps(1e30f), axis_exit(bx, r.ox, r.dx, lo, hi)),
                                    axis_exit(by, r.oy, r.dy, lo, hi)),
                      axis_exit(bz, r.oz, r.dz, lo, hi));
    const __m256 z_skip = _mm256_add_ps(_mm256_max_ps(z, exit), r.eps);
    const __m256 z_unobserved = _mm256_add_ps(z, r.unobserved_step);
    const __m256 step = _mm256_max_ps(one, _mm256_mul_ps(_mm256_mul_ps(step_factor, f), mu));
    const __m256 z_positive = _mm256_add_ps(z, _mm256_mul_ps(step, r.z_per_voxel));
    const __m256i skip = _mm256_or_si256(missing, empty);
    const __m256i moves_prev = _mm256_or_si256(empty, positive);  // z_prev = z
    z_prev = _mm256_blendv_ps(z_prev, z, _mm256_castsi256_ps(moves_prev));
    __m256 z_next = _mm256_blendv_ps(z, z_skip, _mm256_castsi256_ps(skip));
    z_next = _mm256_blendv_ps(z_next, z_unobserved, _mm256_castsi256_ps(unobserved));
    z = _mm256_blendv_ps(z_next, z_positive, _mm256_castsi256_ps(positive));
    const __m256i to_false = _mm256_or_si256(missing, unobserved);
    prev_positive = _mm256_or_si256(_mm256_andnot_si256(to_false, prev_positive), moves_prev);
    stopped = _mm256_or_si256(stopped, negative);
    marching = _mm256_andnot_si256(negative, marching);
    marching = _mm256_and_si256(marching, _mm256_castps_si256(_mm256_cmp_ps(z, r.z_end, _CMP_LE_OQ)));
  }
  _mm256_store_ps(z0, z);
  _mm256_store_ps(zp0, z_prev);
  _mm256_store_si256(reinterpret_cast<__m256i*>(pp0), prev_positive);
  const int resumed = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_or_si256(stopped, marching)));
  for (int i = 0; i < kPacketLanes; ++i) {
    states[i] = {z0[i], zp0[i], pp0[i] != 0};
    resume[i] = (resumed >> i) & 1;
  }
}

namespace {

/// The 4x4x4 neighbourhood of central_gradient_colour on eight lanes: per axis a and offset i (0..3) the
/// voxel index part of voxel g_a + i and, per half of the lanes, whether it lies in the next block (64-bit
/// masks); and the blocks each lane's neighbourhood spans.
struct Neighbourhood {
  __m256i part[3][4];
  __m256i next[3][4][2];
  alignas(32) long long block[8][kPacketLanes] = {};  // [x | 2 y | 4 z block offset][lane]
};

FDSLAM_AVX2 __m256i select(__m256i a, __m256i b, __m256i take_b) {
  return _mm256_castpd_si256(
      _mm256_blendv_pd(_mm256_castsi256_pd(a), _mm256_castsi256_pd(b), _mm256_castsi256_pd(take_b)));
}

/// Lanes 4 h .. 4 h + 3 of the blocks at offset o.
__attribute__((target("avx2"), always_inline)) inline __m256i half_lanes(const Neighbourhood& n, int o,
                                                                         int h) {
  return _mm256_load_si256(reinterpret_cast<const __m256i*>(&n.block[o][4 * h]));
}

/// Voxel (x, y, z) of the neighbourhood (offsets 0..3) in the lanes of `mask`: tsdf | weight << 16 in `word`,
/// r | g << 8 | b << 16 in `rgb`.
__attribute__((target("avx2"), always_inline)) inline void gather_neighbour(const Neighbourhood& n, int x,
                                                                            int y, int z, __m256i mask,
                                                                            __m256i& word, __m256i& rgb) {
  const __m256i index = _mm256_add_epi32(_mm256_add_epi32(n.part[0][x], n.part[1][y]), n.part[2][z]);
  __m256i voxel[2];
  for (int h = 0; h < 2; ++h) {
    const __m256i mx = n.next[0][x][h], my = n.next[1][y][h], mz = n.next[2][z][h];
    const __m256i y0 = select(select(half_lanes(n, 0, h), half_lanes(n, 1, h), mx),
                              select(half_lanes(n, 2, h), half_lanes(n, 3, h), mx), my);
    const __m256i y1 = select(select(half_lanes(n, 4, h), half_lanes(n, 5, h), mx),
                              select(half_lanes(n, 6, h), half_lanes(n, 7, h), mx), my);
    const __m256i block = select(y0, y1, mz);
    const __m128i i = h ? _mm256_extracti128_si256(index, 1) : _mm256_castsi256_si128(index);
    const __m256i m =
        _mm256_cvtepi32_epi64(h ? _mm256_extracti128_si256(mask, 1) : _mm256_castsi256_si128(mask));
    const __m256i addr = _mm256_add_epi64(block, _mm256_slli_epi64(_mm256_cvtepi32_epi64(i), 3));
    voxel[h] = _mm256_mask_i64gather_epi64(_mm256_setzero_si256(), static_cast<const long long*>(nullptr),
                                           addr, m, 1);
  }
  // Each 64-bit voxel: low dword tsdf | weight, high dword rgb. Split them into eight-lane registers.
  const __m256i split = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  const __m256i lo = _mm256_permutevar8x32_epi32(voxel[0], split),
                hi = _mm256_permutevar8x32_epi32(voxel[1], split);
  word = _mm256_permute2x128_si256(lo, hi, 0x20);
  rgb = _mm256_permute2x128_si256(lo, hi, 0x31);
}

FDSLAM_AVX2 __m256 channel(__m256i rgb, int shift) {
  return _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(rgb, shift), _mm256_set1_epi32(0xff)));
}

/// Sets up the 4x4x4 neighbourhood with minimum corner g in the lanes of `lanes` (bit mask)
/// and looks up the blocks it spans (scalar look-ups, as central_gradient_colour makes them). Returns the
/// lanes whose blocks are all allocated, as a lane mask.
FDSLAM_AVX2 __m256i neighbourhood_of(const VolumeView& vol, const __m256i g[3], int lanes, BlockCache& cache,
                                     Neighbourhood& n) {
  alignas(32) int origin[3][kPacketLanes], spans[3][kPacketLanes];
  for (int a = 0; a < 3; ++a) {
    const __m256i l = _mm256_and_si256(g[a], _mm256_set1_epi32(kBlockMask));
    for (int i = 0; i < 4; ++i) {
      const __m256i li = _mm256_add_epi32(l, _mm256_set1_epi32(i));
      const __m256i next = _mm256_cmpgt_epi32(li, _mm256_set1_epi32(kBlockMask));
      n.next[a][i][0] = _mm256_cvtepi32_epi64(_mm256_castsi256_si128(next));
      n.next[a][i][1] = _mm256_cvtepi32_epi64(_mm256_extracti128_si256(next, 1));
      n.part[a][i] = _mm256_sllv_epi32(_mm256_and_si256(li, _mm256_set1_epi32(kBlockMask)),
                                       _mm256_set1_epi32(kBlockShift * a));
      if (i == 3) _mm256_store_si256(reinterpret_cast<__m256i*>(spans[a]), next);
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(origin[a]), g[a]);
  }
  alignas(32) int found[kPacketLanes] = {};
  for (int i = 0; i < kPacketLanes; ++i) {
    if (!((lanes >> i) & 1)) continue;
    found[i] = -1;
    for (int o = 0; o < 8 && found[i]; ++o) {
      const int ox = o & 1, oy = (o >> 1) & 1, oz = (o >> 2) & 1;
      if ((ox && !spans[0][i]) || (oy && !spans[1][i]) || (oz && !spans[2][i])) continue;
      const VoxelBlock* block = find_block(vol, block_of(origin[0][i]) + ox, block_of(origin[1][i]) + oy,
                                           block_of(origin[2][i]) + oz, cache);
      if (!block) found[i] = 0;
      n.block[o][i] = static_cast<long long>(reinterpret_cast<std::uintptr_t>(block));
    }
  }
  return load_lanes(found);
}

/// trilinear_weights on eight lanes.
FDSLAM_AVX2 void trilinear_lanes(const __m256 f[3], __m256 w[8]) {
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 wx[2] = {_mm256_sub_ps(one, f[0]), f[0]}, wy[2] = {_mm256_sub_ps(one, f[1]), f[1]},
               wz[2] = {_mm256_sub_ps(one, f[2]), f[2]};
  for (int c = 0; c < 8; ++c)
    w[c] = _mm256_mul_ps(_mm256_mul_ps(wx[c & 1], wy[(c >> 1) & 1]), wz[(c >> 2) & 1]);
}

}  // namespace

// central_gradient_colour on eight lanes, the same operations in the same order.
FDSLAM_AVX2 void surface_packet_avx2(const VolumeView& vol, const Float3 q[kPacketLanes], int lanes,
                                     BlockCache& cache, Float3 gradient[kPacketLanes],
                                     Float3 colour[kPacketLanes], bool ok[kPacketLanes]) {
  alignas(32) float qc[3][kPacketLanes] = {};
  for (int i = 0; i < kPacketLanes; ++i)
    if ((lanes >> i) & 1) {
      qc[0][i] = q[i].x;
      qc[1][i] = q[i].y;
      qc[2][i] = q[i].z;
    }
  Neighbourhood n;
  __m256i g[3];
  __m256 f[3];
  for (int a = 0; a < 3; ++a) {
    const __m256 qa = _mm256_load_ps(qc[a]);
    g[a] = _mm256_sub_epi32(floor_lanes(qa), _mm256_set1_epi32(1));  // neighbourhood origin
    f[a] = _mm256_sub_ps(qa, _mm256_cvtepi32_ps(_mm256_add_epi32(g[a], _mm256_set1_epi32(1))));
  }
  const __m256i mask = neighbourhood_of(vol, g, lanes, cache, n);
  __m256i seen = mask;
  // Per corner c: its TSDF t[c] and its outer neighbours' on each axis (raw int16 as float), and its colour.
  __m256 t[8], outer[8][3], rgb[8][3];
  for (int c = 0; c < 8; ++c) {
    const int cx = c & 1, cy = (c >> 1) & 1, cz = (c >> 2) & 1, x = 1 + cx, y = 1 + cy, z = 1 + cz;
    __m256i word, colour_word, unused;
    gather_neighbour(n, x, y, z, mask, word, colour_word);
    seen = _mm256_and_si256(seen, observed(word));
    t[c] = raw_tsdf(word);
    for (int k = 0; k < 3; ++k) rgb[c][k] = channel(colour_word, 8 * k);
    const int nb[3][3] = {{3 * cx, y, z}, {x, 3 * cy, z}, {x, y, 3 * cz}};
    for (int a = 0; a < 3; ++a) {
      gather_neighbour(n, nb[a][0], nb[a][1], nb[a][2], mask, word, unused);
      seen = _mm256_and_si256(seen, observed(word));
      outer[c][a] = raw_tsdf(word);
    }
  }
  // trilinear_weights, then the sums of central_gradient_colour in corner order.
  __m256 weights[8];
  trilinear_lanes(f, weights);
  __m256 grad[3] = {_mm256_setzero_ps(), _mm256_setzero_ps(), _mm256_setzero_ps()};
  __m256 sum[3] = {_mm256_setzero_ps(), _mm256_setzero_ps(), _mm256_setzero_ps()};
  for (int c = 0; c < 8; ++c) {
    const __m256 w = weights[c];
    for (int a = 0; a < 3; ++a) {
      const __m256 other = t[c ^ (1 << a)];
      const __m256 diff =
          ((c >> a) & 1) ? _mm256_sub_ps(outer[c][a], other) : _mm256_sub_ps(other, outer[c][a]);
      grad[a] = _mm256_add_ps(grad[a], _mm256_mul_ps(w, diff));
    }
    for (int k = 0; k < 3; ++k) sum[k] = _mm256_add_ps(sum[k], _mm256_mul_ps(w, rgb[c][k]));
  }
  const __m256 scale = _mm256_set1_ps(0.5f / kTsdfScale);
  alignas(32) float out[6][kPacketLanes];
  for (int a = 0; a < 3; ++a) {
    _mm256_store_ps(out[a], _mm256_mul_ps(scale, grad[a]));
    _mm256_store_ps(out[3 + a], sum[a]);
  }
  const int good = _mm256_movemask_ps(_mm256_castsi256_ps(seen));
  for (int i = 0; i < kPacketLanes; ++i) {
    ok[i] = (good >> i) & 1;
    gradient[i] = {out[0][i], out[1][i], out[2][i]};
    colour[i] = {out[3][i], out[4][i], out[5][i]};
  }
}

#else

void march_packet_avx2(const VolumeView&, const RaycastParams&, const Ray*, const float*, BlockCache&,
                       MarchState*, bool*) {
  assert(false && "march_packet_avx2 without AVX2");
}

void surface_packet_avx2(const VolumeView&, const Float3*, int, BlockCache&, Float3*, Float3*, bool*) {
  assert(false && "surface_packet_avx2 without AVX2");
}

#endif

}  // namespace fdslam::map
