#pragma once
// Trilinear interpolation of the voxel grid (voxel centres on the integer lattice, coordinates q in voxel
// units: q = p_volume / voxel_size). Corner c of the cell at floor(q) is floor(q) + (c & 1, c >> 1 & 1,
// c >> 2 & 1); its trilinear weight is prod_i (f_i if bit i else 1 - f_i), f = q - floor(q).
#include "fdslam/map/kernel_types.hpp"

namespace fdslam::map {

/// Offsets of the 8 cell corners inside one block (index = x + 8 y + 64 z).
inline constexpr int kCornerOffset[8] = {0, 1, 8, 9, 64, 65, 72, 73};

/// Pointers to the 8 corner voxels of the cell with minimum corner g; false when one is unallocated or
/// unobserved (weight 0).
inline bool gather_corners(const VolumeView& vol, int gx, int gy, int gz, BlockCache& cache,
                           const Voxel* corner[8]) {
  const int lx = local_of(gx), ly = local_of(gy), lz = local_of(gz);
  const int bx = block_of(gx), by = block_of(gy), bz = block_of(gz);
  if (lx < kBlockMask && ly < kBlockMask && lz < kBlockMask) {  // fast path: one block
    const VoxelBlock* block = find_block(vol, bx, by, bz, cache);
    if (!block) return false;
    const Voxel* v0 = &block->voxels[voxel_index(lx, ly, lz)];
    for (int c = 0; c < 8; ++c) {
      corner[c] = v0 + kCornerOffset[c];
      if (corner[c]->weight == 0) return false;
    }
    return true;
  }
  // A block border: look up the 2, 4 or 8 blocks the corners fall in (once each), then index into them.
  const int ex = lx == kBlockMask, ey = ly == kBlockMask, ez = lz == kBlockMask;
  const VoxelBlock* blocks[8];
  for (int o = 0; o < 8; ++o) {
    const int ox = o & 1, oy = (o >> 1) & 1, oz = (o >> 2) & 1;
    if (ox > ex || oy > ey || oz > ez) continue;
    blocks[o] = find_block(vol, bx + ox, by + oy, bz + oz, cache);
    if (!blocks[o]) return false;
  }
  for (int c = 0; c < 8; ++c) {
    const int x = lx + (c & 1), y = ly + ((c >> 1) & 1), z = lz + ((c >> 2) & 1);
    const int o = (x >> kBlockShift) | ((y >> kBlockShift) << 1) | ((z >> kBlockShift) << 2);
    corner[c] = &blocks[o]->voxels[voxel_index(x & kBlockMask, y & kBlockMask, z & kBlockMask)];
    if (corner[c]->weight == 0) return false;
  }
  return true;
}

/// Trilinear weights of the 8 corners for fractional position f in [0, 1)^3.
inline void trilinear_weights(Float3 f, float w[8]) {
  const float wx[2] = {1.0f - f.x, f.x}, wy[2] = {1.0f - f.y, f.y}, wz[2] = {1.0f - f.z, f.z};
  for (int c = 0; c < 8; ++c) w[c] = wx[c & 1] * wy[(c >> 1) & 1] * wz[(c >> 2) & 1];
}

/// Interpolated normalised TSDF at q (voxel units); false when a corner is unobserved.
inline bool sample_tsdf(const VolumeView& vol, Float3 q, BlockCache& cache, float& tsdf) {
  const int gx = floor_int(q.x), gy = floor_int(q.y), gz = floor_int(q.z);
  const Voxel* corner[8];
  if (!gather_corners(vol, gx, gy, gz, cache, corner)) return false;
  float w[8];
  trilinear_weights({q.x - gx, q.y - gy, q.z - gz}, w);
  float s = 0.0f;
  for (int c = 0; c < 8; ++c) s += w[c] * static_cast<float>(corner[c]->tsdf);
  tsdf = s * (1.0f / kTsdfScale);
  return true;
}

/// Everything interpolated at one point.
struct TrilinearSample {
  float tsdf = 0.0f;    ///< normalised, in [-1, 1]
  float weight = 0.0f;  ///< observations
  Float3 colour;        ///< RGB in [0, 255]
  Float3 gradient;      ///< d tsdf / d q (per voxel) of the trilinear interpolant, in the volume frame
};

/// Interpolated TSDF, weight, colour and the analytic gradient of the trilinear interpolant at q (the limit
/// of its central differences); false when a corner is unobserved.
inline bool sample_full(const VolumeView& vol, Float3 q, BlockCache& cache, TrilinearSample& s) {
  const int gx = floor_int(q.x), gy = floor_int(q.y), gz = floor_int(q.z);
  const Voxel* corner[8];
  if (!gather_corners(vol, gx, gy, gz, cache, corner)) return false;
  const Float3 f{q.x - gx, q.y - gy, q.z - gz};
  float w[8];
  trilinear_weights(f, w);
  s = TrilinearSample{};
  for (int c = 0; c < 8; ++c) {
    const Voxel& v = *corner[c];
    const float t = decode_tsdf(v.tsdf);
    s.tsdf += w[c] * t;
    s.weight += w[c] * decode_weight(v.weight);
    s.colour = s.colour + w[c] * Float3{float(v.r), float(v.g), float(v.b)};
    // d w_c / d f_i = w_c / (f_i or 1 - f_i) with sign: product of the other two axes' weights.
    const float ax = (c & 1) ? f.x : 1.0f - f.x, ay = ((c >> 1) & 1) ? f.y : 1.0f - f.y;
    const float az = ((c >> 2) & 1) ? f.z : 1.0f - f.z;
    const float sx = (c & 1) ? 1.0f : -1.0f, sy = ((c >> 1) & 1) ? 1.0f : -1.0f,
                sz = ((c >> 2) & 1) ? 1.0f : -1.0f;
    s.gradient = s.gradient + t * Float3{sx * ay * az, sy * ax * az, sz * ax * ay};
  }
  return true;
}

/// Trilinear interpolation over the observed corners only, with their weights renormalised (for global
/// fusion, so the edge of the observed region survives resampling); false when the observed corners carry
/// less than `min_support` of the trilinear weight. The gradient is not computed.
inline bool sample_observed(const VolumeView& vol, Float3 q, BlockCache& cache, float min_support,
                            TrilinearSample& s) {
  const int gx = floor_int(q.x), gy = floor_int(q.y), gz = floor_int(q.z);
  float w[8];
  trilinear_weights({q.x - gx, q.y - gy, q.z - gz}, w);
  s = TrilinearSample{};
  float support = 0.0f;
  for (int c = 0; c < 8; ++c) {
    const int x = gx + (c & 1), y = gy + ((c >> 1) & 1), z = gz + ((c >> 2) & 1);
    const VoxelBlock* block = find_block(vol, block_of(x), block_of(y), block_of(z), cache);
    if (!block) continue;
    const Voxel& v = block->voxels[voxel_index(local_of(x), local_of(y), local_of(z))];
    if (!v.weight) continue;
    support += w[c];
    s.tsdf += w[c] * decode_tsdf(v.tsdf);
    s.weight += w[c] * decode_weight(v.weight);
    s.colour = s.colour + w[c] * Float3{float(v.r), float(v.g), float(v.b)};
  }
  if (support < min_support || !(support > 0.0f)) return false;
  const float inv = 1.0f / support;
  s.tsdf *= inv;
  s.weight *= inv;
  s.colour = inv * s.colour;
  return true;
}

/// TSDF gradient by central differences of the trilinear interpolant, (F(q + h e_i) - F(q - h e_i)) / 2h with
/// h = 1 voxel (tsdf units per voxel); false when a voxel of the 4x4x4 neighbourhood it reads is unobserved.
/// The neighbourhood spans at most 2 blocks per axis, looked up once each.
inline bool central_gradient(const VolumeView& vol, Float3 q, BlockCache& cache, Float3& gradient) {
  const int g[3] = {floor_int(q.x) - 1, floor_int(q.y) - 1, floor_int(q.z) - 1};  // neighbourhood origin
  const float f[3] = {q.x - float(g[0] + 1), q.y - float(g[1] + 1), q.z - float(g[2] + 1)};
  int block[3][4], local[3][4];  // per axis and offset 0..3: block offset (0 / 1) and local coordinate
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < 4; ++i) {
      block[a][i] = (local_of(g[a]) + i) >> kBlockShift;
      local[a][i] = (local_of(g[a]) + i) & kBlockMask;
    }
  const VoxelBlock* blocks[8] = {};
  for (int o = 0; o < 8; ++o) {
    const int ox = o & 1, oy = (o >> 1) & 1, oz = (o >> 2) & 1;
    if (ox > block[0][3] || oy > block[1][3] || oz > block[2][3]) continue;
    blocks[o] = find_block(vol, block_of(g[0]) + ox, block_of(g[1]) + oy, block_of(g[2]) + oz, cache);
    if (!blocks[o]) return false;
  }
  float t[4][4][4];  // [z][y][x]
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const VoxelBlock* b = blocks[block[0][x] | (block[1][y] << 1) | (block[2][z] << 2)];
        const Voxel& v = b->voxels[voxel_index(local[0][x], local[1][y], local[2][z])];
        if (!v.weight) return false;
        t[z][y][x] = decode_tsdf(v.tsdf);
      }
  // Trilinear sample of the cell with minimum corner (1 + ox, 1 + oy, 1 + oz) at fractions f.
  const auto tri = [&](int ox, int oy, int oz) {
    const int x = 1 + ox, y = 1 + oy, z = 1 + oz;
    const auto lerp = [](float a, float b, float w) { return a + w * (b - a); };
    const float c00 = lerp(t[z][y][x], t[z][y][x + 1], f[0]),
                c10 = lerp(t[z][y + 1][x], t[z][y + 1][x + 1], f[0]);
    const float c01 = lerp(t[z + 1][y][x], t[z + 1][y][x + 1], f[0]);
    const float c11 = lerp(t[z + 1][y + 1][x], t[z + 1][y + 1][x + 1], f[0]);
    return lerp(lerp(c00, c10, f[1]), lerp(c01, c11, f[1]), f[2]);
  };
  gradient =
      0.5f * Float3{tri(1, 0, 0) - tri(-1, 0, 0), tri(0, 1, 0) - tri(0, -1, 0), tri(0, 0, 1) - tri(0, 0, -1)};
  return true;
}

/// The same gradient as central_gradient and the trilinear colour at q, from only the 32 voxels they need, in
/// one pass: F(q + e_i) - F(q - e_i) is the trilinear interpolation, over the cell corners c, of the voxel
/// differences t[c + e_i] - t[c - e_i] (the interpolant is linear in the voxel values and commutes with
/// integer shifts), so each corner needs itself and its outer neighbour on each axis (the other neighbour is
/// a corner). gradient: tsdf units per voxel, volume frame; colour: RGB in [0, 255]. False when one of those
/// voxels is unobserved or a block of the 4x4x4 neighbourhood is unallocated.
inline bool central_gradient_colour(const VolumeView& vol, Float3 q, BlockCache& cache, Float3& gradient,
                                    Float3& colour) {
  const int g[3] = {floor_int(q.x) - 1, floor_int(q.y) - 1, floor_int(q.z) - 1};  // neighbourhood origin
  const Float3 f{q.x - float(g[0] + 1), q.y - float(g[1] + 1), q.z - float(g[2] + 1)};
  // Per axis and offset 0..3: the block bit (x: 1, y: 2, z: 4) and the voxel index part within that block.
  int bit[3][4], part[3][4];
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < 4; ++i) {
      const int l = local_of(g[a]) + i;
      bit[a][i] = (l >> kBlockShift) << a;
      part[a][i] = (l & kBlockMask) << (kBlockShift * a);
    }
  const VoxelBlock* blocks[8] = {};
  for (int o = 0; o < 8; ++o) {
    const int ox = o & 1, oy = (o >> 1) & 1, oz = (o >> 2) & 1;
    if ((ox && !bit[0][3]) || (oy && !bit[1][3]) || (oz && !bit[2][3])) continue;
    blocks[o] = find_block(vol, block_of(g[0]) + ox, block_of(g[1]) + oy, block_of(g[2]) + oz, cache);
    if (!blocks[o]) return false;
  }
  const auto at = [&](int x, int y, int z) -> const Voxel& {
    return blocks[bit[0][x] | bit[1][y] | bit[2][z]]->voxels[part[0][x] + part[1][y] + part[2][z]];
  };
  float t[8], outer[8][3];  // per corner: its TSDF and that of its outer neighbour on each axis (raw int16)
  const Voxel* corner[8];
  bool observed = true;
  for (int c = 0; c < 8; ++c) {
    const int cx = c & 1, cy = (c >> 1) & 1, cz = (c >> 2) & 1, x = 1 + cx, y = 1 + cy, z = 1 + cz;
    corner[c] = &at(x, y, z);
    const Voxel& nx = at(3 * cx, y, z);
    const Voxel& ny = at(x, 3 * cy, z);
    const Voxel& nz = at(x, y, 3 * cz);
    observed = observed && corner[c]->weight && nx.weight && ny.weight && nz.weight;
    t[c] = float(corner[c]->tsdf);
    outer[c][0] = float(nx.tsdf);
    outer[c][1] = float(ny.tsdf);
    outer[c][2] = float(nz.tsdf);
  }
  if (!observed) return false;
  float w[8];
  trilinear_weights(f, w);
  Float3 grad, rgb;
  for (int c = 0; c < 8; ++c) {
    // Difference (+ neighbour) - (- neighbour): the outer neighbour is + for a corner at offset 2.
    const auto diff = [&](int axis) {
      const float other = t[c ^ (1 << axis)];
      return ((c >> axis) & 1) ? outer[c][axis] - other : other - outer[c][axis];
    };
    grad = grad + w[c] * Float3{diff(0), diff(1), diff(2)};
    rgb = rgb + w[c] * Float3{float(corner[c]->r), float(corner[c]->g), float(corner[c]->b)};
  }
  gradient = (0.5f / kTsdfScale) * grad;
  colour = rgb;
  return true;
}

/// Gradient and colour at a surface point q: central_gradient_colour where its voxels are observed, else the
/// analytic gradient of the cell's trilinear interpolant (sample_full). Only s.gradient and s.colour are
/// meaningful on return; false when a corner of the cell is unobserved.
inline bool sample_surface(const VolumeView& vol, Float3 q, BlockCache& cache, TrilinearSample& s) {
  if (central_gradient_colour(vol, q, cache, s.gradient, s.colour)) return true;
  return sample_full(vol, q, cache, s);
}

}  // namespace fdslam::map
