#include "fdslam/session/plausibility.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <spdlog/fmt/fmt.h>

#include "fdslam/core/error.hpp"
#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/eval/stats.hpp"
#include "fdslam/map/voxel.hpp"

namespace fdslam::session {
namespace {

constexpr double kNearestMedian = 0.5, kFarthestMedian = 8.0;  // m; what RGB-D cameras see indoors
constexpr double kMinFovDeg = 30.0, kMaxFovDeg = 130.0;        // Kinect ~57-62, D435 87, Azure wide 120
constexpr double kMaxPrincipalOffset = 0.2;                    // of the image size
constexpr double kPi = 3.14159265358979323846;

/// The conventional depth scale (1000: mm, 5000: TUM, 1: whole metres) that brings `median` (m, read at
/// `scale`) into the range RGB-D cameras see, or 0.
double fitting_scale(double median, double scale) {
  for (const double s : {1000.0, 5000.0, 1.0}) {
    const double m = median * scale / s;
    if (s != scale && m >= 0.7 && m <= 5.0) return s;
  }
  return 0.0;
}

std::string depth_warning(const SensorSample& s) {
  const double m = s.median_depth;
  if (m <= 0.0 || (m >= kNearestMedian && m <= kFarthestMedian)) return {};
  std::string w = fmt::format("the median depth is {:.2f} m, {} than RGB-D cameras see ({}-{} m)", m,
                              m < kNearestMedian ? "nearer" : "farther", kNearestMedian, kFarthestMedian);
  if (const double fit = fitting_scale(m, s.depth_scale); fit > 0.0)
    w += fmt::format(": if the depth is stored as {}, --depth-scale {:.0f} would make it {:.2f} m",
                     fit == 1000.0 ? "millimetres"
                     : fit == 1.0  ? "whole metres"
                                   : "1/5000 m (TUM)",
                     fit, m * s.depth_scale / fit);
  else
    w += fmt::format(" (depth scale {:.0f} units/m: check --depth-scale)", s.depth_scale);
  return w;
}

}  // namespace

std::vector<std::string> plausibility_warnings(const SensorSample& s) {
  std::vector<std::string> out;
  if (std::string w = depth_warning(s); !w.empty()) out.push_back(std::move(w));
  const PinholeCamera& c = s.camera;
  const double fov = 2.0 * std::atan(0.5 * c.width / c.fx) * 180.0 / kPi;
  if (fov < kMinFovDeg || fov > kMaxFovDeg)
    out.push_back(
        fmt::format("the horizontal field of view is {:.1f} deg (fx {:g} px at {} px wide), outside "
                    "any RGB-D camera's {:.0f}-{:.0f} deg: check --intrinsics",
                    fov, c.fx, c.width, kMinFovDeg, kMaxFovDeg));
  const double du = std::abs(c.cx - 0.5 * (c.width - 1)) / c.width,
               dv = std::abs(c.cy - 0.5 * (c.height - 1)) / c.height;
  if (du > kMaxPrincipalOffset || dv > kMaxPrincipalOffset)
    out.push_back(
        fmt::format("the principal point ({:g}, {:g}) is far from the image centre ({:g}, {:g}): "
                    "check --intrinsics (fx,fy,cx,cy order)",
                    c.cx, c.cy, 0.5 * (c.width - 1), 0.5 * (c.height - 1)));
  return out;
}

double median_valid_depth(const cv::Mat& depth) {
  std::vector<double> v;
  v.reserve(depth.total());
  for (int r = 0; r < depth.rows; ++r) {
    const float* row = depth.ptr<float>(r);
    for (int u = 0; u < depth.cols; ++u)
      if (is_valid_depth(row[u])) v.push_back(row[u]);
  }
  return eval::median(std::move(v));
}

double estimated_frame_map_bytes(const cv::Mat& depth, const PinholeCamera& c, const map::TsdfConfig& tsdf) {
  const double block = tsdf.voxel_size * map::kBlockSize;
  double area = 0.0;  // m^2 the valid pixels in the integration range cover
  for (int r = 0; r < depth.rows; ++r) {
    const float* row = depth.ptr<float>(r);
    for (int u = 0; u < depth.cols; ++u) {
      const double z = row[u];
      if (z >= tsdf.min_depth && z <= tsdf.max_depth) area += (z / c.fx) * (z / c.fy);
    }
  }
  const double along_ray = std::ceil(2.0 * tsdf.truncation / block) + 1.0;
  const double blocks = std::max(1.0, area / (block * block)) * along_ray;
  return blocks * double(map::kBlockVoxels * sizeof(map::Voxel));
}

void refuse_exploding_map(const cv::Mat& depth, const PinholeCamera& camera, const map::TsdfConfig& tsdf,
                          double limit_bytes, const std::string& what) {
  const double bytes = estimated_frame_map_bytes(depth, camera, tsdf);
  if (bytes <= limit_bytes) return;
  throw InputError(fmt::format(
      "{}: integrating this frame alone would take about {:.1f} GB of map (voxel {:g} m, truncation {:g} m, "
      "fx {:g} px), over the {:.1f} GB allowed: check --intrinsics and pipeline.tsdf.voxel_size",
      what, bytes / 1e9, tsdf.voxel_size, tsdf.truncation, camera.fx, limit_bytes / 1e9));
}

double default_max_map_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? 0.25 * double(pages) * double(page) : 4e9;
}

}  // namespace fdslam::session
