// TsdfVolume::raycast: per-tile depth bounds from the blocks in view, then one ray per pixel (parallel rows).
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/map/range_image.hpp"
#include "fdslam/map/raycast_kernels.hpp"
#include "fdslam/map/tsdf_volume.hpp"

namespace fdslam::map {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void prepare(const PinholeCamera& camera, SurfaceImage& out) {
  out.camera = camera;
  const cv::Size size(camera.width, camera.height);
  out.points.create(size, CV_32FC3);
  out.normals.create(size, CV_32FC3);
  out.intensity.create(size, CV_32FC1);
}

/// Writes one pixel of the output from a hit at z-depth z (camera ray k = K^-1 (u, v, 1)).
void write_hit(const RaycastParams& rp, Float3 k, float z, const TrilinearSample& s, cv::Vec3f& point,
               cv::Vec3f& normal, float& intensity) {
  const Float3 p = z * k;
  Float3 n = rp.T_volume_camera.rotate_inverse(s.gradient);  // gradient points to + (free space)
  const float len = std::sqrt(dot(n, n));
  if (!(len > 0.0f)) {
    point = normal = cv::Vec3f(kNaN, kNaN, kNaN);
    intensity = kNaN;
    return;
  }
  n = (dot(n, p) > 0.0f ? -1.0f : 1.0f) / len * n;  // toward the camera
  point = cv::Vec3f(p.x, p.y, p.z);
  normal = cv::Vec3f(n.x, n.y, n.z);
  intensity = (0.299f * s.colour.x + 0.587f * s.colour.y + 0.114f * s.colour.z) / 255.0f;
}

}  // namespace

SurfaceImage TsdfVolume::raycast(const PinholeCamera& camera, const Pose& T_volume_camera) const {
  SurfaceImage out;
  raycast(camera, T_volume_camera, out);
  return out;
}

void TsdfVolume::raycast(const PinholeCamera& camera, const Pose& T_volume_camera, SurfaceImage& out) const {
  camera.validate("TsdfVolume::raycast camera");
  if (!is_finite(T_volume_camera)) throw InputError("TsdfVolume::raycast: T_volume_camera is not finite");
  prepare(camera, out);
  RaycastParams rp;
  rp.T_volume_camera = to_rigid_f(T_volume_camera);
  rp.camera = to_camera_f(camera);
  rp.inv_voxel_size = 1.0f / voxel_size();
  rp.truncation_voxels = truncation() / voxel_size();
  rp.step_factor = static_cast<float>(config_.raycast_step_factor);
  const float z_near = static_cast<float>(config_.min_depth);
  const float z_far = static_cast<float>(config_.raycast_max_depth);
  const RangeImage range =
      compute_range_image(*this, rp.camera, to_rigid_f(T_volume_camera.inverse()), z_near, z_far);
  const VolumeView vol = view();
  tbb::parallel_for(tbb::blocked_range<int>(0, camera.height, 2), [&](const tbb::blocked_range<int>& rows) {
    BlockCache cache;
    for (int v = rows.begin(); v < rows.end(); ++v) {
      auto* points = out.points.ptr<cv::Vec3f>(v);
      auto* normals = out.normals.ptr<cv::Vec3f>(v);
      auto* intensity = out.intensity.ptr<float>(v);
      for (int u = 0; u < camera.width; ++u) {
        // The tile's bounds hold every crossing on this ray (range_image.hpp), so the march starts at the
        // bound: a nearest voxel that is already negative there is confirmed on trilinear samples, looking
        // back one voxel and more (raycast_kernels.hpp).
        const float z0 = std::max(z_near, range.begin(u, v)), z1 = std::min(z_far, range.end(u, v));
        float z = 0.0f;
        TrilinearSample s;
        if (z0 <= z1 && raycast_ray(vol, rp, float(u), float(v), z0, z1, cache, z, s))
          write_hit(rp, rp.camera.ray(float(u), float(v)), z, s, points[u], normals[u], intensity[u]);
        else {
          points[u] = normals[u] = cv::Vec3f(kNaN, kNaN, kNaN);
          intensity[u] = kNaN;
        }
      }
    }
  });
}

}  // namespace fdslam::map
