// TsdfVolume::raycast: per-tile depth bounds from the blocks in view, then one ray per pixel (parallel rows).
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/map/range_image.hpp"
#include "fdslam/map/raycast_kernels.hpp"
#include "fdslam/map/raycast_simd.hpp"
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

/// The output pointers of one image row.
struct RowOutput {
  cv::Vec3f* points;
  cv::Vec3f* normals;
  float* intensity;
  void miss(int u) const {
    points[u] = normals[u] = cv::Vec3f(kNaN, kNaN, kNaN);
    intensity[u] = kNaN;
  }
};

/// The ray of pixel (u, v), its march state at its tile's bound and the z where its march ends
/// (range_image.hpp: the tile's bounds hold every crossing on the ray, so the march starts at the bound; a
/// nearest voxel that is already negative there is confirmed on trilinear samples, looking back one voxel and
/// more). A start past z_end leaves nothing to march.
struct PixelRay {
  Ray ray;
  MarchState start;
  float z_end;
};

PixelRay pixel_ray(const RaycastParams& rp, const RangeImage& range, float z_near, float z_far, int u,
                   int v) {
  PixelRay p;
  p.ray = ray_of(rp, float(u), float(v));
  p.start = march_start(p.ray, std::max(z_near, range.begin(u, v)));
  p.z_end = std::min(z_far, range.end(u, v));
  return p;
}

/// raycast_ray from state s, writing pixel (u, v) on a hit; false on a miss (nothing written).
bool march(const VolumeView& vol, const RaycastParams& rp, const Ray& ray, MarchState s, float z_end,
           BlockCache& cache, int u, int v, const RowOutput& row) {
  float z = 0.0f;
  TrilinearSample hit;
  if (!raycast_ray(vol, rp, ray, s, z_end, cache, z, hit)) return false;
  write_hit(rp, rp.camera.ray(float(u), float(v)), z, hit, row.points[u], row.normals[u], row.intensity[u]);
  return true;
}

/// Pixels u .. u + 7 of row v (raycast_simd.hpp; the same image as the scalar loop): the packet march to each
/// ray's first negative voxel, march_to_crossing from there (bracket, refinement), then the gradient and
/// colour of all crossings as a packet (sample_surface's cell gradient for the lanes where the central
/// differences cannot be read).
void raycast_packet(const VolumeView& vol, const RaycastParams& rp, const RangeImage& range, float z_near,
                    float z_far, int u, int v, BlockCache& cache, const RowOutput& row) {
  Ray rays[kPacketLanes];
  MarchState states[kPacketLanes];
  float z_end[kPacketLanes];
  for (int i = 0; i < kPacketLanes; ++i) {
    const PixelRay p = pixel_ray(rp, range, z_near, z_far, u + i, v);
    rays[i] = p.ray;
    states[i] = p.start;
    z_end[i] = p.z_end;
  }
  bool resume[kPacketLanes];
  march_packet_avx2(vol, rp, rays, z_end, cache, states, resume);
  float z_hit[kPacketLanes];
  Float3 q[kPacketLanes];
  int crossings = 0;  // bit i: lane i has a crossing at z_hit[i], q[i]
  for (int i = 0; i < kPacketLanes; ++i)
    if (resume[i] && march_to_crossing(vol, rp, rays[i], states[i], z_end[i], cache, z_hit[i])) {
      crossings |= 1 << i;
      q[i] = rays[i].at(z_hit[i]);
    }
  Float3 gradient[kPacketLanes], colour[kPacketLanes];
  bool sampled[kPacketLanes];
  surface_packet_avx2(vol, q, crossings, cache, gradient, colour, sampled);
  for (int i = 0; i < kPacketLanes; ++i) {
    const int x = u + i;
    TrilinearSample s;
    s.gradient = gradient[i];
    s.colour = colour[i];
    if (((crossings >> i) & 1) && (sampled[i] || sample_surface(vol, q[i], cache, s)))
      write_hit(rp, rp.camera.ray(float(x), float(v)), z_hit[i], s, row.points[x], row.normals[x],
                row.intensity[x]);
    else
      row.miss(x);
  }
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
  const bool packets = uses_avx2();
  tbb::parallel_for(tbb::blocked_range<int>(0, camera.height, 2), [&](const tbb::blocked_range<int>& rows) {
    BlockCache cache;
    for (int v = rows.begin(); v < rows.end(); ++v) {
      RowOutput row{out.points.ptr<cv::Vec3f>(v), out.normals.ptr<cv::Vec3f>(v), out.intensity.ptr<float>(v)};
      int u = 0;
      if (packets)
        for (; u + kPacketLanes <= camera.width; u += kPacketLanes)
          raycast_packet(vol, rp, range, z_near, z_far, u, v, cache, row);
      for (; u < camera.width; ++u) {
        const PixelRay p = pixel_ray(rp, range, z_near, z_far, u, v);
        if (!march(vol, rp, p.ray, p.start, p.z_end, cache, u, v, row)) row.miss(u);
      }
    }
  });
}

}  // namespace fdslam::map
