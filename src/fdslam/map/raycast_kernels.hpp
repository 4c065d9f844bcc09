#pragma once
// Per-ray kernel of TSDF ray-casting (KinectFusion, Newcombe et al. 2011, Sec. 3.5). A ray is parameterised
// by z-depth: q(z) = o + z d in voxel units, with o the camera centre and d = R K^-1 (u, v, 1) / voxel_size.
#include <algorithm>
#include <cmath>

#include "fdslam/map/sample_kernels.hpp"

namespace fdslam::map {

struct RaycastParams {
  RigidF T_volume_camera;
  CameraF camera;
  float inv_voxel_size = 100.0f;
  float truncation_voxels = 4.0f;  ///< mu in voxels
  float step_factor = 0.8f;        ///< free-space step = step_factor * tsdf * mu
};

/// The z at which q(z) leaves the box [8 b + lo, 8 b + hi)^3 (voxel units) it is in.
inline float box_exit_z(Float3 o, Float3 d, int bx, int by, int bz, float lo, float hi) {
  float z = 1e30f;
  const float o3[3] = {o.x, o.y, o.z}, d3[3] = {d.x, d.y, d.z};
  const int b3[3] = {bx, by, bz};
  for (int i = 0; i < 3; ++i) {
    if (d3[i] > 0.0f)
      z = std::min(z, (float(b3[i] * kBlockSize) + hi - o3[i]) / d3[i]);
    else if (d3[i] < 0.0f)
      z = std::min(z, (float(b3[i] * kBlockSize) + lo - o3[i]) / d3[i]);
  }
  return z;
}

/// True when nearest voxel g is at least one voxel inside its block on every axis, so every trilinear cell
/// containing q (corners within one voxel of g) lies in g's block.
inline bool in_block_interior(int gx, int gy, int gz) {
  const auto inside = [](int g) { return local_of(g) >= 1 && local_of(g) < kBlockMask; };
  return inside(gx) && inside(gy) && inside(gz);
}

/// Zero crossing between (z_a, F_a > 0) and (z_b, F_b <= 0) by linear interpolation of the trilinear
/// samples: z* = z_a + (z_b - z_a) F_a / (F_a - F_b) (Newcombe et al. 2011, Sec. 3.5).
inline float interpolate_crossing(float z_a, float f_a, float z_b, float f_b) {
  return z_a + (z_b - z_a) * f_a / (f_a - f_b);
}

enum class Bracket {
  Hit,       ///< z_hit holds the refined crossing
  Positive,  ///< the trilinear TSDF at z_b is still positive: the crossing, if any, lies ahead
  None,      ///< no + to - crossing here (negative on both sides, or a sample reads unobserved voxels)
};

/// Confirms a sign change seen on nearest voxels between z_a and z_b with trilinear samples and refines it:
/// Hit with z_hit when the interpolated TSDF crosses from + to - in [z_a - 1 voxel, z_b]. Just behind a
/// surface seen at grazing angles the cell at z_b may touch unobserved voxels; z_b then backs off toward
/// z_a by half voxels.
inline Bracket bracket_crossing(const VolumeView& vol, Float3 o, Float3 d, float z_a, float z_b,
                                float z_per_voxel, BlockCache& cache, float& z_hit) {
  float f_a, f_b;
  bool sampled = sample_tsdf(vol, o + z_b * d, cache, f_b);
  while (!sampled && z_b - 0.5f * z_per_voxel > z_a) {
    z_b -= 0.5f * z_per_voxel;
    sampled = sample_tsdf(vol, o + z_b * d, cache, f_b);
  }
  if (!sampled) return Bracket::None;
  if (f_b > 0.0f) return Bracket::Positive;
  const bool sampled_a = sample_tsdf(vol, o + z_a * d, cache, f_a);
  if (!sampled_a || f_a <= 0.0f) {  // the crossing is before z_a, or z_a is unreadable: one voxel back
    if (sampled_a) {
      z_b = z_a;
      f_b = f_a;
    }
    z_a -= z_per_voxel;
    if (!sample_tsdf(vol, o + z_a * d, cache, f_a) || f_a <= 0.0f) return Bracket::None;
  }
  z_hit = interpolate_crossing(z_a, f_a, z_b, f_b);
  return Bracket::Hit;
}

/// The ray of pixel (u, v) in voxel units: q(z) = o + z d, z the camera z-depth (m).
struct Ray {
  Float3 o;           ///< camera centre
  Float3 o_nearest;   ///< o + 0.5: floor(o_nearest + z d) is the nearest voxel of q(z)
  Float3 d;           ///< R K^-1 (u, v, 1) / voxel_size
  float z_per_voxel;  ///< z advance per voxel of distance along the ray
  float eps;          ///< 1e-3 voxel in z: past a box's exit plane
  Float3 at(float z) const { return o + z * d; }  ///< q(z)
};

inline Ray ray_of(const RaycastParams& rp, float u, float v) {
  Ray r;
  r.o = rp.inv_voxel_size * Float3{rp.T_volume_camera.t[0], rp.T_volume_camera.t[1], rp.T_volume_camera.t[2]};
  r.d = rp.inv_voxel_size * rp.T_volume_camera.rotate(rp.camera.ray(u, v));
  r.z_per_voxel = 1.0f / std::sqrt(dot(r.d, r.d));
  r.eps = 1e-3f * r.z_per_voxel;
  r.o_nearest = r.o + Float3{0.5f, 0.5f, 0.5f};
  return r;
}

/// Where a march stands: the z it visits next, the z it visited last and whether that voxel was positive.
/// Every variable the march loop changes is here, so a march can stop and resume (raycast_simd.hpp marches
/// eight rays at once up to their first negative voxel and resumes them here).
struct MarchState {
  float z = 0.0f;
  float z_prev = 0.0f;
  bool prev_positive = true;
};

/// The state at z_begin: before it there is no crossing cell, so nothing negative either.
inline MarchState march_start(const Ray& r, float z_begin) {
  return {z_begin, z_begin - r.z_per_voxel, true};
}

/// Marches the ray from state s to z_end (m, z-depth) and finds the first + to - zero crossing of the TSDF.
/// Unallocated blocks are skipped to their exit and blocks without a zero crossing to their last voxel layer;
/// the march reads the nearest voxel and steps step_factor * tsdf * mu (>= 1 voxel) in observed space, mu / 2
/// in unobserved space; a sign change is then confirmed and refined on trilinear samples. Returns true with
/// z_hit at the first crossing.
inline bool march_to_crossing(const VolumeView& vol, const RaycastParams& rp, const Ray& r, MarchState s,
                              float z_end, BlockCache& cache, float& z_hit) {
  const Float3 o = r.o, d = r.d;
  const float z_per_voxel = r.z_per_voxel, eps = r.eps;
  float z = s.z, z_prev = s.z_prev;
  bool prev_positive = s.prev_positive;
  while (z <= z_end) {
    const Float3 q = r.o_nearest + z * d;
    const int gx = floor_int(q.x), gy = floor_int(q.y), gz = floor_int(q.z);
    const int bx = block_of(gx), by = block_of(gy), bz = block_of(gz);
    const VoxelBlock* block = find_block(vol, bx, by, bz, cache);
    if (!block) {  // every cell with this nearest voxel has an unallocated corner
      z = std::max(z, box_exit_z(r.o_nearest, d, bx, by, bz, 0.0f, kBlockSize)) + eps;
      prev_positive = false;
      continue;
    }
    if (!vol.surface[cache.index] && in_block_interior(gx, gy, gz)) {  // no crossing cell here
      z_prev = z;
      z = std::max(z, box_exit_z(r.o_nearest, d, bx, by, bz, 1.0f, kBlockMask)) + eps;
      prev_positive = true;
      continue;
    }
    const Voxel& voxel = block->voxels[voxel_index(local_of(gx), local_of(gy), local_of(gz))];
    if (voxel.weight == 0) {
      z += 0.5f * rp.truncation_voxels * z_per_voxel;
      prev_positive = false;
      continue;
    }
    const float f = decode_tsdf(voxel.tsdf);
    if (f <= 0.0f) {
      const float z_a = prev_positive ? z_prev : z - z_per_voxel;
      switch (bracket_crossing(vol, o, d, z_a, z, z_per_voxel, cache, z_hit)) {
        case Bracket::Hit:
          return true;
        case Bracket::Positive:  // the nearest voxel is across the surface, the ray not yet: half a voxel on
          prev_positive = true;
          z_prev = z;
          z += 0.5f * z_per_voxel;
          continue;
        case Bracket::None:
          break;
      }
    }
    prev_positive = f > 0.0f;
    z_prev = z;
    z += std::max(1.0f, f > 0.0f ? rp.step_factor * f * rp.truncation_voxels : 0.5f * rp.truncation_voxels) *
         z_per_voxel;
  }
  return false;
}

/// march_to_crossing, then the gradient and colour at the crossing (sample_surface: central differences
/// (+-1 voxel) of the trilinear TSDF where the voxels they read are observed); false on a miss.
inline bool raycast_ray(const VolumeView& vol, const RaycastParams& rp, const Ray& r, MarchState s,
                        float z_end, BlockCache& cache, float& z_hit, TrilinearSample& hit) {
  return march_to_crossing(vol, rp, r, s, z_end, cache, z_hit) &&
         sample_surface(vol, r.at(z_hit), cache, hit);
}

}  // namespace fdslam::map
