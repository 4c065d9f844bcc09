#include "fdslam/odometry/pyramid.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <opencv2/imgproc.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/odometry/kernels.hpp"

namespace fdslam::odometry {
namespace {

using kernels::Float3;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kMaxDepth = 1e6f;  ///< m; larger (inf) depths are invalid

/// Runs body(v) for every row, rows in parallel.
template <class Body>
void for_rows(int rows, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<int>(0, rows, 8), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v < r.end(); ++v) body(v);
  });
}

void require_even(const cv::Size& size, const char* what) {
  if (size.width % 2 != 0 || size.height % 2 != 0 || size.width < 2 || size.height < 2)
    throw InputError(std::string(what) + ": cannot halve an image of size " + std::to_string(size.width) +
                     "x" + std::to_string(size.height) + " (pyramid levels need even sizes)");
}

/// Depth-aware 2x2 downsampling of a depth image (kernels::consistent_subset).
cv::Mat halve_depth(const cv::Mat& depth) {
  require_even(depth.size(), "odometry pyramid");
  cv::Mat out(depth.rows / 2, depth.cols / 2, CV_32FC1);
  for_rows(out.rows, [&](int v) {
    const float* r0 = depth.ptr<float>(2 * v);
    const float* r1 = depth.ptr<float>(2 * v + 1);
    float* o = out.ptr<float>(v);
    for (int u = 0; u < out.cols; ++u) {
      float z[4] = {r0[2 * u], r0[2 * u + 1], r1[2 * u], r1[2 * u + 1]};
      for (float& d : z) d = (d > 0.0f && d < kMaxDepth) ? d : 0.0f;  // NaN / inf -> invalid
      float mean = 0.0f;
      o[u] = kernels::consistent_subset(z, mean) ? mean : 0.0f;
    }
  });
  return out;
}

/// Grey level in [0, 1] (ITU-R 601 luma, as cv::cvtColor) of an RGB image.
cv::Mat intensity_of(const cv::Mat& rgb) {
  cv::Mat grey, out;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  grey.convertTo(out, CV_32F, 1.0 / 255.0);
  return out;
}

cv::Mat halve_intensity(const cv::Mat& intensity) {
  cv::Mat out;
  cv::resize(intensity, out, cv::Size(intensity.cols / 2, intensity.rows / 2), 0, 0, cv::INTER_AREA);
  return out;
}

/// True when neighbour point q (xyz; NaN x when invalid) is on the surface of the point at depth z_p, that
/// is within `threshold` = depth_jump_threshold(z_p) in depth (the depth jump test).
inline bool same_surface(float z_p, float threshold, const float* q) {
  return !std::isnan(q[0]) && std::fabs(q[2] - z_p) <= threshold;
}

inline Float3 load3(const float* q) {
  return {q[0], q[1], q[2]};
}

/// Difference along one image axis at p: central where both neighbours are on p's surface, one-sided where
/// one is; false where neither is.
inline bool axis_difference(const Float3& p, float threshold, const float* prev, const float* next,
                            Float3& d) {
  const bool a = same_surface(p.z, threshold, prev), b = same_surface(p.z, threshold, next);
  if (a && b)
    d = load3(next) - load3(prev);
  else if (b)
    d = load3(next) - p;
  else if (a)
    d = p - load3(prev);
  return a || b;
}

/// Normal at the point `mid` (xyz) of an inner pixel from its neighbours' cross products (Newcombe 2011
/// Eq. 5), oriented toward the camera; `up` / `down` are the same pixel in the rows above and below. False
/// without neighbours on its surface or for a degenerate cross product.
inline bool normal_at(const float* up, const float* mid, const float* down, Float3& n) {
  const Float3 p = load3(mid);
  if (std::isnan(p.x)) return false;
  const float threshold = kernels::depth_jump_threshold(p.z);
  Float3 du, dv;
  if (!axis_difference(p, threshold, mid - 3, mid + 3, du)) return false;
  if (!axis_difference(p, threshold, up, down, dv)) return false;
  n = kernels::cross(dv, du);
  const float len = std::sqrt(kernels::squared_norm(n));
  if (!(len > 0.0f)) return false;
  n = ((kernels::dot(n, p) > 0.0f ? -1.0f : 1.0f) / len) * n;
  return true;
}

/// Normals of the point image `smooth`; pixels without a normal (the border rows and columns among them)
/// get NaN in `points` too. Row by row over raw pointers: both images are CV_32FC3.
cv::Mat normals_of(const cv::Mat& smooth, cv::Mat& points) {
  cv::Mat normals(points.size(), CV_32FC3);
  const int rows = points.rows, cols = points.cols;
  if (cols == 0) return normals;
  for_rows(rows, [&](int v) {
    float* n_row = normals.ptr<float>(v);
    float* p_row = points.ptr<float>(v);
    const auto no_normal = [&](int u) {
      for (int i = 0; i < 3; ++i) n_row[3 * u + i] = p_row[3 * u + i] = kNaN;
    };
    if (v == 0 || v == rows - 1) {
      for (int u = 0; u < cols; ++u) no_normal(u);
      return;
    }
    const float* up = smooth.ptr<float>(v - 1);
    const float* mid = smooth.ptr<float>(v);
    const float* down = smooth.ptr<float>(v + 1);
    no_normal(0);
    for (int u = 1; u < cols - 1; ++u) {
      Float3 n;
      if (!normal_at(up + 3 * u, mid + 3 * u, down + 3 * u, n)) {
        no_normal(u);
        continue;
      }
      n_row[3 * u] = n.x, n_row[3 * u + 1] = n.y, n_row[3 * u + 2] = n.z;
    }
    no_normal(cols - 1);
  });
  return normals;
}

/// x where `keep`, else +0: `keep ? x : 0.0f` as a bit mask, which the compiler vectorises where it keeps a
/// floating-point select as a branch (it may not speculate float operations under -ftrapping-math).
inline float keep_if(bool keep, float x) {
  return std::bit_cast<float>(std::bit_cast<std::uint32_t>(x) & (0u - static_cast<std::uint32_t>(keep)));
}

/// One term of smooth_depth's window sum: depth d counts when valid and within `threshold` of the centre's z.
inline void add_if_near(float d, float z, float threshold, float& sum, float& n) {
  const bool use = (d > 0.0f) & (std::fabs(d - z) <= threshold);  // both evaluated: no branch
  sum += keep_if(use, d);
  n += keep_if(use, 1.0f);
}

/// smooth_depth's inner pixels of one row (`row`, between the rows `above` and `below`) into `out`, the nine
/// terms in a fixed order: a plain loop over unaliased rows that the compiler vectorises (4 pixels a step),
/// each lane doing the scalar operations in the scalar order.
void smooth_row(const float* __restrict above, const float* __restrict row, const float* __restrict below,
                float* __restrict out, int cols) {
  for (int u = 1; u < cols - 1; ++u) {
    const float z = row[u], threshold = kernels::depth_jump_threshold(z);
    float sum = 0.0f, n = 0.0f;
    add_if_near(above[u - 1], z, threshold, sum, n);
    add_if_near(above[u], z, threshold, sum, n);
    add_if_near(above[u + 1], z, threshold, sum, n);
    add_if_near(row[u - 1], z, threshold, sum, n);
    add_if_near(row[u], z, threshold, sum, n);
    add_if_near(row[u + 1], z, threshold, sum, n);
    add_if_near(below[u - 1], z, threshold, sum, n);
    add_if_near(below[u], z, threshold, sum, n);
    add_if_near(below[u + 1], z, threshold, sum, n);
    out[u] = keep_if(z > 0.0f, sum / n);  // 0 / 0 where nothing counts: z <= 0 there, and the result 0
  }
}

/// Depth-gated 3x3 box filter for the normals (a hard-range bilateral filter, cf. Newcombe 2011 Eq. 2): the
/// mean of the valid depths in the 3x3 window within depth_jump_threshold of the centre pixel's depth (the
/// border rows / columns are copied).
cv::Mat smooth_depth(const cv::Mat& depth) {
  cv::Mat out = depth.clone();
  for_rows(depth.rows, [&](int v) {
    if (v == 0 || v == depth.rows - 1) return;
    smooth_row(depth.ptr<float>(v - 1), depth.ptr<float>(v), depth.ptr<float>(v + 1), out.ptr<float>(v),
               depth.cols);
  });
  return out;
}

/// Points from the measured depth; normals from the smoothed depth (noise in normals costs far more than in
/// points: a normal from 1-pixel differences of Kinect depth at 3 m is off by tens of degrees).
SurfaceImage surface_level(const cv::Mat& depth, const cv::Mat& intensity, const PinholeCamera& camera) {
  SurfaceImage s;
  s.camera = camera;
  s.points = points_from_depth(depth, camera);
  s.normals = normals_of(points_from_depth(smooth_depth(depth), camera), s.points);
  s.intensity = intensity;
  return s;
}

void validate_frame_input(const cv::Mat& depth, const cv::Mat& rgb, const PinholeCamera& camera) {
  camera.validate("odometry frame camera");
  if (depth.type() != CV_32FC1) throw InputError("odometry: depth image must be CV_32FC1 (metres)");
  if (depth.cols != camera.width || depth.rows != camera.height)
    throw InputError("odometry: depth image " + std::to_string(depth.cols) + "x" +
                     std::to_string(depth.rows) + " does not match the camera " + camera.to_string());
  if (rgb.empty()) return;
  if (rgb.type() != CV_8UC3) throw InputError("odometry: colour image must be CV_8UC3 (RGB)");
  if (rgb.size() != depth.size())
    throw InputError("odometry: colour image " + std::to_string(rgb.cols) + "x" + std::to_string(rgb.rows) +
                     " and depth image " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                     " differ in size");
}

/// Sum of the masked pixels of a 2x2 block of a 3-channel image.
cv::Vec3f block_sum3(const cv::Mat& m, int u, int v, int mask) {
  cv::Vec3f s(0, 0, 0);
  for (int i = 0; i < 4; ++i)
    if (mask & (1 << i)) s += m.at<cv::Vec3f>(2 * v + i / 2, 2 * u + i % 2);
  return s;
}

/// One output pixel of downsample(): averages over the block's consistent subset.
void downsample_pixel(const SurfaceImage& in, SurfaceImage& out, int u, int v) {
  float z[4];
  for (int i = 0; i < 4; ++i) {
    const float pz = in.points.at<cv::Vec3f>(2 * v + i / 2, 2 * u + i % 2)[2];
    z[i] = std::isnan(pz) ? 0.0f : pz;
  }
  float mean_z = 0.0f;
  const int mask = kernels::consistent_subset(z, mean_z);
  const int n = std::popcount(static_cast<unsigned>(mask));
  const cv::Vec3f nan3(kNaN, kNaN, kNaN);
  const cv::Vec3f normal = n ? block_sum3(in.normals, u, v, mask) : nan3;
  const float len = std::sqrt(normal.dot(normal));
  const bool ok = n > 0 && len > 0.0f;
  out.points.at<cv::Vec3f>(v, u) = ok ? block_sum3(in.points, u, v, mask) / static_cast<float>(n) : nan3;
  out.normals.at<cv::Vec3f>(v, u) = ok ? normal / len : nan3;
  if (in.intensity.empty()) return;
  float sum = 0.0f;
  for (int i = 0; i < 4; ++i)
    if (mask & (1 << i)) sum += in.intensity.at<float>(2 * v + i / 2, 2 * u + i % 2);
  out.intensity.at<float>(v, u) = ok ? sum / static_cast<float>(n) : kNaN;
}

}  // namespace

void validate_surface(const SurfaceImage& s, const char* what) {
  const std::string w(what);
  s.camera.validate(w + " camera");
  const cv::Size size(s.camera.width, s.camera.height);
  if (s.points.type() != CV_32FC3 || s.points.size() != size)
    throw InputError(w + ": points must be CV_32FC3 of the camera's size " + s.camera.to_string());
  if (s.normals.type() != CV_32FC3 || s.normals.size() != size)
    throw InputError(w + ": normals must be CV_32FC3 of the points' size");
  if (!s.intensity.empty() && (s.intensity.type() != CV_32FC1 || s.intensity.size() != size))
    throw InputError(w + ": intensity must be empty or CV_32FC1 of the points' size");
}

FramePyramid build_pyramid(const cv::Mat& depth_m, const cv::Mat& rgb, const PinholeCamera& camera,
                           int levels, cv::Size base_size) {
  assert(levels >= 1);
  validate_frame_input(depth_m, rgb, camera);
  if (base_size.empty()) base_size = depth_m.size();
  cv::Mat depth = depth_m, intensity = rgb.empty() ? cv::Mat() : intensity_of(rgb);
  PinholeCamera cam = camera;
  while (depth.cols > base_size.width && depth.rows > base_size.height) {
    depth = halve_depth(depth);
    if (!intensity.empty()) intensity = halve_intensity(intensity);
    cam = cam.scaled(0.5);
  }
  if (depth.size() != base_size)
    throw InputError("odometry: pyramid base size " + std::to_string(base_size.width) + "x" +
                     std::to_string(base_size.height) + " is not the frame size " + camera.to_string() +
                     " divided by a power of two");
  FramePyramid pyramid;
  pyramid.levels.push_back(surface_level(depth, intensity, cam));
  for (int l = 1; l < levels; ++l) {
    depth = halve_depth(depth);
    if (!intensity.empty()) intensity = halve_intensity(intensity);
    cam = cam.scaled(0.5);
    pyramid.levels.push_back(surface_level(depth, intensity, cam));
  }
  return pyramid;
}

SurfaceImage downsample(const SurfaceImage& in) {
  validate_surface(in, "odometry model");
  require_even(in.points.size(), "odometry model pyramid");
  SurfaceImage out;
  out.camera = in.camera.scaled(0.5);
  out.points.create(in.points.rows / 2, in.points.cols / 2, CV_32FC3);
  out.normals.create(out.points.size(), CV_32FC3);
  if (!in.intensity.empty()) out.intensity.create(out.points.size(), CV_32FC1);
  for_rows(out.points.rows, [&](int v) {
    for (int u = 0; u < out.points.cols; ++u) downsample_pixel(in, out, u, v);
  });
  return out;
}

std::vector<SurfaceImage> build_model_pyramid(const SurfaceImage& surface, int levels) {
  assert(levels >= 1);
  validate_surface(surface, "odometry model");
  std::vector<SurfaceImage> out{surface};
  for (int l = 1; l < levels; ++l) out.push_back(downsample(out.back()));
  return out;
}

}  // namespace fdslam::odometry
