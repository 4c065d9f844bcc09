#include "fdslam/map/range_image.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "fdslam/map/tsdf_volume.hpp"

namespace fdslam::map {

namespace {

/// Image-space bounds of a box: pixel rectangle and z-range of its part in front of z_near.
struct Footprint {
  float u0 = 1e30f, v0 = 1e30f, u1 = -1e30f, v1 = -1e30f, z0 = 1e30f, z1 = -1e30f;

  void add(const CameraF& cam, Float3 p) {
    const float u = cam.fx * p.x / p.z + cam.cx, v = cam.fy * p.y / p.z + cam.cy;
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    v0 = std::min(v0, v);
    v1 = std::max(v1, v);
    z0 = std::min(z0, p.z);
    z1 = std::max(z1, p.z);
  }
  bool empty() const { return z0 > z1; }
};

/// The camera-frame footprint of the volume box [lo, lo + size] (m), clipped at z = z_near: its corners
/// in front, and where its edges cross the plane.
Footprint project_box(const CameraF& cam, const RigidF& T, Float3 lo, Float3 size, float z_near) {
  const Float3 p0 = T.apply(lo), ex = size.x * T.column(0), ey = size.y * T.column(1),
               ez = size.z * T.column(2);
  Float3 p[8];
  bool any_behind = false;
  Footprint fp;
  for (int c = 0; c < 8; ++c) {
    p[c] = p0 + float(c & 1) * ex + float((c >> 1) & 1) * ey + float((c >> 2) & 1) * ez;
    if (p[c].z >= z_near)
      fp.add(cam, p[c]);
    else
      any_behind = true;
  }
  if (!any_behind || fp.empty()) return fp;
  for (int c = 0; c < 8; ++c)
    for (int axis = 0; axis < 3; ++axis) {
      const int d = c | (1 << axis);
      if (d == c || (p[c].z >= z_near) == (p[d].z >= z_near)) continue;
      const float t = (z_near - p[c].z) / (p[d].z - p[c].z);
      Float3 q = p[c] + t * (p[d] - p[c]);
      q.z = z_near;
      fp.add(cam, q);
    }
  return fp;
}

bool outside(const Footprint& fp, const CameraF& cam, float z_far) {
  if (fp.empty() || fp.z0 > z_far) return true;
  return fp.u1 < -0.5f || fp.v1 < -0.5f || fp.u0 > cam.width - 0.5f || fp.v0 > cam.height - 0.5f;
}

RangeImage empty_range(const CameraF& cam) {
  RangeImage r;
  r.tile = std::max(1, (cam.width + 80) / 160);  // 4 px at 640x480, 2 px at 320x240
  r.tiles_x = (cam.width + r.tile - 1) / r.tile;
  r.tiles_y = (cam.height + r.tile - 1) / r.tile;
  r.z_min.assign(static_cast<std::size_t>(r.tiles_x * r.tiles_y), 1e30f);
  r.z_max.assign(r.z_min.size(), -1e30f);
  return r;
}

/// Widens the bounds of the tiles holding the pixel centres in [u0, u1] x [v0, v1] to [z0, z1].
void widen(RangeImage& r, float u0, float v0, float u1, float v1, float z0, float z1) {
  if (!(u1 >= 0.0f && v1 >= 0.0f)) return;
  const int px0 = std::max(0, ceil_int(u0)), py0 = std::max(0, ceil_int(v0));
  const int px1 = floor_int(std::min(u1, 1e6f)), py1 = floor_int(std::min(v1, 1e6f));
  if (px0 > px1 || py0 > py1) return;
  const int tx0 = px0 / r.tile, ty0 = py0 / r.tile;
  const int tx1 = std::min(r.tiles_x - 1, px1 / r.tile), ty1 = std::min(r.tiles_y - 1, py1 / r.tile);
  for (int ty = ty0; ty <= ty1; ++ty) {
    float* lo = &r.z_min[static_cast<std::size_t>(ty * r.tiles_x)];
    float* hi = &r.z_max[static_cast<std::size_t>(ty * r.tiles_x)];
    for (int tx = tx0; tx <= tx1; ++tx) {
      lo[tx] = std::min(lo[tx], z0);
      hi[tx] = std::max(hi[tx], z1);
    }
  }
}

/// Splats the crossing voxels of one block (see CrossingMask) in groups of 2x2x2: a crossing that a voxel n
/// stands for lies in the cube n +- 1 voxel, so one near a marked voxel of the group with centre c lies in
/// the cube c +- 1.5 voxels. In the camera frame that cube lies inside the box c +- h, h_i = 1.5 voxels *
/// sum_j |R_ij| (`half`, the same for every group). Its part with p_z >= z_lo = max(c_z - h_z, z_near) > 0
/// projects within u in f [min (c_x - h_x) / p_z, max (c_x + h_x) / p_z] + c_u over p_z in
/// [z_lo, c_z + h_z] (and likewise in v), at a z-depth in [c_z - h_z, c_z + h_z].
void splat_block(const BlockAxes& axes, const CrossingMask& mask, const CameraF& cam, Float3 half,
                 float z_near, float z_far, RangeImage& out) {
  constexpr int n = kBlockSize;
  // Extremes of x / z over x in [x0, x1], z in [z0, z1] (0 < z0 <= z1).
  const auto lowest = [](float x0, float inv_z0, float inv_z1) {
    return x0 * (x0 >= 0.0f ? inv_z1 : inv_z0);
  };
  const auto highest = [](float x1, float inv_z0, float inv_z1) {
    return x1 * (x1 >= 0.0f ? inv_z0 : inv_z1);
  };
  for (int gz = 0; gz < n; gz += 2)
    for (int gy = 0; gy < n; gy += 2) {
      const int row = gy + n * gz;
      const unsigned bits = mask.rows[row] | mask.rows[row + 1] | mask.rows[row + n] | mask.rows[row + n + 1];
      const unsigned pairs = (bits | (bits >> 1)) & 0x55u;  // bit 2 g: the group at x = 2 g, 2 g + 1
      if (!pairs) continue;
      const Float3 start = axes.row(gy, gz) + 0.5f * (axes.dx + axes.dy + axes.dz);
      for (unsigned m = pairs; m; m &= m - 1) {
        const Float3 c = start + float(__builtin_ctz(m)) * axes.dx;
        const float z0 = c.z - half.z, z1 = c.z + half.z;
        if (z1 < z_near || z0 > z_far) continue;
        const float inv_lo = 1.0f / std::max(z0, z_near), inv_hi = 1.0f / z1;
        const float u0 = cam.fx * lowest(c.x - half.x, inv_lo, inv_hi) + cam.cx;
        const float u1 = cam.fx * highest(c.x + half.x, inv_lo, inv_hi) + cam.cx;
        const float v0 = cam.fy * lowest(c.y - half.y, inv_lo, inv_hi) + cam.cy;
        const float v1 = cam.fy * highest(c.y + half.y, inv_lo, inv_hi) + cam.cy;
        widen(out, u0, v0, u1, v1, z0, z1);
      }
    }
}

}  // namespace

RangeImage compute_range_image(const TsdfVolume& volume, const CameraF& cam, const RigidF& T, float z_near,
                               float z_far) {
  const float s = volume.voxel_size();
  assert(z_near > 0.0f);
  // Half extents, in the camera frame, of a group's cube of +-1.5 voxels (see splat_block).
  const auto extent = [&](int i) {
    return 1.5f * s * (std::fabs(T.r[3 * i]) + std::fabs(T.r[3 * i + 1]) + std::fabs(T.r[3 * i + 2]));
  };
  const Float3 half{extent(0), extent(1), extent(2)};
  // A chunk's or block's crossing voxels lie inside it, their groups' cubes within 2 voxels of it.
  const float chunk_extent = (kBlockSize * kBlockSize + 4) * s, block_extent = (kBlockSize + 3) * s;
  tbb::enumerable_thread_specific<RangeImage> partial([&] { return empty_range(cam); });
  const auto& chunks = volume.chunks();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks.size()), [&](const auto& range) {
    RangeImage& image = partial.local();
    for (std::size_t c = range.begin(); c < range.end(); ++c) {
      const Eigen::Vector3i lo = volume.chunk_coord(c) * (kBlockSize * kBlockSize);
      const Float3 lo_m{(lo.x() - 2) * s, (lo.y() - 2) * s, (lo.z() - 2) * s};
      const Float3 chunk_size{chunk_extent, chunk_extent, chunk_extent};
      if (outside(project_box(cam, T, lo_m, chunk_size, z_near), cam, z_far)) continue;
      for (const std::int32_t b : chunks[c]) {
        if (!volume.has_surface(b)) continue;
        const Eigen::Vector3i coord = volume.pool().coord(b);
        const Eigen::Vector3i g = coord * kBlockSize;
        const Float3 block_lo{(g.x() - 2) * s, (g.y() - 2) * s, (g.z() - 2) * s};
        const Float3 block_size{block_extent, block_extent, block_extent};
        if (outside(project_box(cam, T, block_lo, block_size, z_near), cam, z_far)) continue;
        splat_block(block_axes(coord.x(), coord.y(), coord.z(), s, T), volume.crossing_mask(b), cam, half,
                    z_near, z_far, image);
      }
    }
  });
  RangeImage out = empty_range(cam);
  for (const RangeImage& image : partial)
    for (std::size_t i = 0; i < out.z_min.size(); ++i) {
      out.z_min[i] = std::min(out.z_min[i], image.z_min[i]);
      out.z_max[i] = std::max(out.z_max[i], image.z_max[i]);
    }
  return out;
}

}  // namespace fdslam::map
