#pragma once
// Kernels of projective TSDF integration (KinectFusion, Newcombe et al. 2011, Sec. 3.3): block allocation
// from a depth image and the per-voxel running-average update.
#include <algorithm>
#include <cstdint>

#include "fdslam/map/crossing_mask.hpp"
#include "fdslam/map/kernel_types.hpp"

namespace fdslam::map {

/// A depth (+ colour) image as plain pointers. depth: z-depth (m), 0 or NaN = invalid. rgb: 3 bytes per
/// pixel, RGB order, or nullptr when there is no colour. Strides in elements (depth) and bytes (rgb).
struct FrameView {
  const float* depth = nullptr;
  int depth_stride = 0;
  const std::uint8_t* rgb = nullptr;
  int rgb_stride = 0;
};

/// RGB of pixel (u, v); f.rgb must be set.
inline Float3 pixel_rgb(const FrameView& f, int u, int v) {
  const std::uint8_t* c = f.rgb + v * f.rgb_stride + 3 * u;
  return {float(c[0]), float(c[1]), float(c[2])};
}

struct IntegrateParams {
  RigidF T_camera_volume;
  CameraF camera;
  float voxel_size = 0.01f;
  float truncation = 0.04f;  ///< mu (m)
  float min_depth = 0.2f, max_depth = 4.0f;
  float max_weight = 64.0f * kWeightScale;  ///< W_max in stored (fixed-point) units
  int weight_power = 0;                     ///< TsdfConfig::depth_weight_power
  float weight_near = 1.0f;                 ///< TsdfConfig::depth_weight_near (m)
};

/// The fixed-point weight of one observation at depth d (m): kWeightScale * min(1, near / d)^power
/// (TsdfConfig::depth_weight_power); the AVX2 kernel computes the same operations in the same order.
inline float observation_weight(float d, const IntegrateParams& ip) {
  if (ip.weight_power == 0) return kWeightScale;
  const float r = std::min(1.0f, ip.weight_near / d);
  float w = r;
  for (int k = 1; k < ip.weight_power; ++k) w *= r;
  return kWeightScale * w;
}

/// The colour part of fuse_voxel: rgb averaged in with weight `weight` against w_old, inv = 1 / (w_old +
/// weight).
inline void fuse_colour(Voxel& v, Float3 rgb, float w_old, float weight, float inv) {
  // A voxel without colour yet (observed so far only in free space, where no colour is fused) takes this
  // one as it is: averaged against the colourless observations' weight, it would come out too dark.
  if ((v.r | v.g | v.b) == 0) {
    v.r = to_u8(rgb.x), v.g = to_u8(rgb.y), v.b = to_u8(rgb.z);
    return;
  }
  v.r = to_u8((w_old * v.r + weight * rgb.x) * inv);
  v.g = to_u8((w_old * v.g + weight * rgb.y) * inv);
  v.b = to_u8((w_old * v.b + weight * rgb.z) * inv);
}

/// Running weighted average (Curless & Levoy 1996, Eq. 2-3; Newcombe et al. 2011, Eq. 11-12) with w = 1:
///   F_k = (W_{k-1} F_{k-1} + w f_k) / (W_{k-1} + w),  W_k = min(W_{k-1} + w, W_max),
/// and the colour averaged with the same weights.
inline void fuse_voxel(Voxel& v, float tsdf, float weight, Float3 rgb, bool has_colour, float max_weight) {
  const float w_old = static_cast<float>(v.weight);
  const float inv = 1.0f / (w_old + weight);
  v.tsdf = encode_tsdf((w_old * decode_tsdf(v.tsdf) + weight * tsdf) * inv);
  if (has_colour) fuse_colour(v, rgb, w_old, weight, inv);
  v.weight = static_cast<std::uint16_t>(std::min(w_old + weight, max_weight) + 0.5f);
}

/// Projective TSDF update of one voxel at p_camera: project to the nearest pixel x, sdf = D(x) - z
/// (Newcombe Eq. 6 with the ray-length factor folded into z-depth), skip if sdf < -mu (behind the band) or
/// the pixel is invalid, else fuse tsdf = min(1, sdf / mu). Colour is fused only inside the band
/// (|sdf| < mu), where it can reach the zero crossing; a saturated free-space voxel is left as it is.
/// The tests are combined into one flag before the single branch: which case a voxel falls in varies
/// from voxel to voxel (a third behind the band, a third in free space, a sixth in it on RedKitchen), and
/// separate branches mispredicted.
inline void integrate_voxel(Voxel& v, Float3 p, const IntegrateParams& ip, const FrameView& f) {
  const float z = std::max(p.z, 1e-3f);
  const float inv_z = 1.0f / z;
  const float u = ip.camera.fx * p.x * inv_z + ip.camera.cx;
  const float w = ip.camera.fy * p.y * inv_z + ip.camera.cy;
  const bool in_image = (p.z > 1e-3f) & (u >= -0.5f) & (w >= -0.5f) & (u < ip.camera.width - 0.5f) &
                        (w < ip.camera.height - 0.5f);
  // Clamped so that the load is always in the image; the result is used only when in_image.
  const int ui = static_cast<int>(std::clamp(u, -0.5f, ip.camera.width - 0.75f) + 0.5f);
  const int vi = static_cast<int>(std::clamp(w, -0.5f, ip.camera.height - 0.75f) + 0.5f);
  const float d = f.depth[vi * f.depth_stride + ui];
  const float sdf = d - z;
  const bool band = sdf < ip.truncation;
  const bool saturated = (v.tsdf == encode_tsdf(1.0f)) & (v.weight >= ip.max_weight);
  // d in range also rejects 0 and NaN; a saturated free-space voxel would not change.
  if (!(in_image & (d >= ip.min_depth) & (d <= ip.max_depth) & (sdf >= -ip.truncation) & (band | !saturated)))
    return;
  const bool colour = band & (f.rgb != nullptr);
  const Float3 rgb = colour ? pixel_rgb(f, ui, vi) : Float3{};
  fuse_voxel(v, band ? sdf / ip.truncation : 1.0f, observation_weight(d, ip), rgb, colour, ip.max_weight);
}

/// Updates all voxels of block (bx, by, bz); camera-frame voxel centres are stepped incrementally.
inline void integrate_block(VoxelBlock& block, int bx, int by, int bz, const IntegrateParams& ip,
                            const FrameView& f) {
  const BlockAxes axes = block_axes(bx, by, bz, ip.voxel_size, ip.T_camera_volume);
  Voxel* v = block.voxels;
  for (int z = 0; z < kBlockSize; ++z)
    for (int y = 0; y < kBlockSize; ++y) {
      const Float3 row = axes.row(y, z);
      for (int x = 0; x < kBlockSize; ++x, ++v) integrate_voxel(*v, row + float(x) * axes.dx, ip, f);
    }
}

/// The signs of a block's observed voxels, one byte per voxel row (y, z) of the block: bit x of
/// negative[y + 8 z] is set when voxel (x, y, z) is observed (weight > 0) with tsdf <= 0, of positive[...]
/// when it is observed with tsdf > 0. Unobserved voxels are in neither.
struct BlockSigns {
  std::uint8_t negative[kBlockSize * kBlockSize] = {};
  std::uint8_t positive[kBlockSize * kBlockSize] = {};
};

inline BlockSigns block_signs(const VoxelBlock& block) {
  BlockSigns s;
  const Voxel* v = block.voxels;
  for (int row = 0; row < kBlockSize * kBlockSize; ++row)
    for (int x = 0; x < kBlockSize; ++x, ++v) {
      if (!v->weight) continue;
      std::uint8_t& bits = v->tsdf > 0 ? s.positive[row] : s.negative[row];
      bits = static_cast<std::uint8_t>(bits | (1u << x));
    }
  return s;
}

inline CrossingMask crossing_mask_of(const BlockSigns& s) {
  constexpr int n = kBlockSize;
  // Positive voxels dilated along x, then each row ORed with its 3x3 neighbourhood of rows in (y, z).
  std::uint8_t pos_x[n * n];
  for (int row = 0; row < n * n; ++row) {
    const unsigned p = s.positive[row];
    pos_x[row] = static_cast<std::uint8_t>(p | (p << 1) | (p >> 1));
  }
  CrossingMask m;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y) {
      unsigned near_positive = 0;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy) {
          const int yy = y + dy, zz = z + dz;
          if (yy >= 0 && yy < n && zz >= 0 && zz < n) near_positive |= pos_x[yy + n * zz];
        }
      const bool face_row = y == 0 || y == n - 1 || z == 0 || z == n - 1;
      const unsigned face = face_row ? 0xFFu : (1u | (1u << (n - 1)));
      m.rows[y + n * z] = static_cast<std::uint8_t>(s.negative[y + n * z] & (near_positive | face));
    }
  return m;
}

/// Whether any voxel of the block is observed with tsdf <= 0: only such blocks can hold a + to - crossing.
inline bool has_negative(const BlockSigns& s) {
  unsigned any = 0;
  for (const std::uint8_t bits : s.negative) any |= bits;
  return any != 0;
}

struct AllocateParams {
  RigidF T_volume_camera;
  CameraF camera;
  float inv_voxel_size = 100.0f;
  float truncation = 0.04f;
  float min_depth = 0.2f, max_depth = 4.0f;
  /// A pixel cell whose depths span more than this (m) is split (depth edges, grazing surfaces), so one
  /// cell never allocates the free space between a foreground and a background.
  float split_depth = 0.04f;
};

/// Emits the keys of all blocks holding a voxel centre inside the axis-aligned box around the frustum piece
/// of pixels [u0, u1] x [v0, v1] (pixel footprints, +-0.5) between z-depths z0 and z1.
template <class Emit>
inline void emit_frustum_blocks(const AllocateParams& ap, int u0, int v0, int u1, int v1, float z0, float z1,
                                Emit& emit) {
  const Float3 r00 = ap.camera.ray(u0 - 0.5f, v0 - 0.5f), r11 = ap.camera.ray(u1 + 0.5f, v1 + 0.5f);
  Float3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  for (int c = 0; c < 8; ++c) {
    const float z = (c & 4) ? z1 : z0;
    const Float3 pc{((c & 1) ? r11.x : r00.x) * z, ((c & 2) ? r11.y : r00.y) * z, z};
    const Float3 p = ap.T_volume_camera.apply(pc);
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  // Voxel centres g * s in [lo, hi]  <=>  g in [ceil(lo / s), floor(hi / s)]; blocks floor(g / 8).
  const float k = ap.inv_voxel_size;
  const int bx0 = block_of(ceil_int(lo.x * k)), bx1 = block_of(floor_int(hi.x * k));
  const int by0 = block_of(ceil_int(lo.y * k)), by1 = block_of(floor_int(hi.y * k));
  const int bz0 = block_of(ceil_int(lo.z * k)), bz1 = block_of(floor_int(hi.z * k));
  for (int bz = bz0; bz <= bz1; ++bz)
    for (int by = by0; by <= by1; ++by)
      for (int bx = bx0; bx <= bx1; ++bx) emit(pack_block(bx, by, bz));
}

/// Allocation for the size x size pixel cell at (u0, v0): every voxel that integrate_voxel may give a
/// |sdf| <= mu projects into the cell with z in [D_min - mu, D_max + mu], so the cell's frustum piece
/// between those depths holds them all (exact cover, no sampling gaps). Cells with a larger depth span than
/// split_depth are split into four, down to single pixels.
template <class Emit>
inline void allocate_cell(const AllocateParams& ap, const FrameView& f, int u0, int v0, int size,
                          Emit& emit) {
  const int u1 = std::min(u0 + size, ap.camera.width) - 1, v1 = std::min(v0 + size, ap.camera.height) - 1;
  float d_min = 1e30f, d_max = -1e30f;
  for (int v = v0; v <= v1; ++v) {
    const float* row = f.depth + v * f.depth_stride;
    for (int u = u0; u <= u1; ++u) {
      const float d = row[u];
      if (!(d >= ap.min_depth && d <= ap.max_depth)) continue;
      d_min = std::min(d_min, d);
      d_max = std::max(d_max, d);
    }
  }
  if (d_min > d_max) return;  // no valid depth
  if (size == 1 || d_max - d_min <= ap.split_depth) {
    emit_frustum_blocks(ap, u0, v0, u1, v1, std::max(d_min - ap.truncation, 1e-3f), d_max + ap.truncation,
                        emit);
    return;
  }
  const int h = size / 2;
  for (int c = 0; c < 4; ++c) {
    const int cu = u0 + (c & 1) * h, cv = v0 + (c >> 1) * h;
    if (cu <= u1 && cv <= v1) allocate_cell(ap, f, cu, cv, h, emit);
  }
}

}  // namespace fdslam::map
