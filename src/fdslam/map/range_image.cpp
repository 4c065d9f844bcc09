#include "fdslam/map/range_image.hpp"

#include <algorithm>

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

/// Widens the bounds of the tiles the footprint covers.
void splat(const Footprint& fp, RangeImage& r) {
  const int tx0 = std::max(0, floor_int((fp.u0 + 0.5f) / r.tile));
  const int ty0 = std::max(0, floor_int((fp.v0 + 0.5f) / r.tile));
  const int tx1 = std::min(r.tiles_x - 1, floor_int((fp.u1 + 0.5f) / r.tile));
  const int ty1 = std::min(r.tiles_y - 1, floor_int((fp.v1 + 0.5f) / r.tile));
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) {
      const int i = ty * r.tiles_x + tx;
      r.z_min[i] = std::min(r.z_min[i], fp.z0);
      r.z_max[i] = std::max(r.z_max[i], fp.z1);
    }
}

RangeImage empty_range(const CameraF& cam) {
  RangeImage r;
  r.tile = cam.width > 400 ? 8 : 4;
  r.tiles_x = (cam.width + r.tile - 1) / r.tile;
  r.tiles_y = (cam.height + r.tile - 1) / r.tile;
  r.z_min.assign(static_cast<std::size_t>(r.tiles_x * r.tiles_y), 1e30f);
  r.z_max.assign(r.z_min.size(), -1e30f);
  return r;
}

}  // namespace

RangeImage compute_range_image(const TsdfVolume& volume, const CameraF& cam, const RigidF& T, float z_near,
                               float z_far) {
  const float s = volume.voxel_size();
  // A chunk's samples use voxels [64 c - 1, 64 c + 64]; a block's crossings lie in its surface box +-1 voxel.
  const float chunk_extent = (kBlockSize * kBlockSize + 1) * s;
  tbb::enumerable_thread_specific<RangeImage> partial([&] { return empty_range(cam); });
  const auto& chunks = volume.chunks();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks.size()), [&](const auto& range) {
    RangeImage& r = partial.local();
    for (std::size_t c = range.begin(); c < range.end(); ++c) {
      const Eigen::Vector3i lo = volume.chunk_coord(c) * (kBlockSize * kBlockSize);
      const Float3 lo_m{(lo.x() - 1) * s, (lo.y() - 1) * s, (lo.z() - 1) * s};
      const Float3 chunk_size{chunk_extent, chunk_extent, chunk_extent};
      if (outside(project_box(cam, T, lo_m, chunk_size, z_near), cam, z_far)) continue;
      for (const std::int32_t b : chunks[c]) {
        if (!volume.has_surface(b)) continue;
        const SurfaceBox& box = volume.surface_box(b);
        const Eigen::Vector3i g = volume.pool().coord(b) * kBlockSize;
        const Float3 box_lo{(g.x() + box.lo[0] - 1) * s, (g.y() + box.lo[1] - 1) * s,
                            (g.z() + box.lo[2] - 1) * s};
        const Float3 box_size{(box.hi[0] - box.lo[0] + 2) * s, (box.hi[1] - box.lo[1] + 2) * s,
                              (box.hi[2] - box.lo[2] + 2) * s};
        const Footprint fp = project_box(cam, T, box_lo, box_size, z_near);
        if (!outside(fp, cam, z_far)) splat(fp, r);
      }
    }
  });
  RangeImage out = empty_range(cam);
  for (const RangeImage& r : partial)
    for (std::size_t i = 0; i < out.z_min.size(); ++i) {
      out.z_min[i] = std::min(out.z_min[i], r.z_min[i]);
      out.z_max[i] = std::max(out.z_max[i], r.z_max[i]);
    }
  return out;
}

}  // namespace fdslam::map
