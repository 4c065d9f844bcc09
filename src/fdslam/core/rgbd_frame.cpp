#include "fdslam/core/rgbd_frame.hpp"

#include <cassert>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace fdslam {

std::size_t count_valid_depth(const cv::Mat& depth) {
  assert(depth.type() == CV_32FC1);
  std::size_t n = 0;
  for (int v = 0; v < depth.rows; ++v) {
    const float* row = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) n += is_valid_depth(row[u]) ? 1 : 0;
  }
  return n;
}

cv::Mat points_from_depth(const cv::Mat& depth, const PinholeCamera& c) {
  assert(depth.type() == CV_32FC1);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  cv::Mat points(depth.size(), CV_32FC3);
  const float ifx = static_cast<float>(1.0 / c.fx), ify = static_cast<float>(1.0 / c.fy);
  const float cx = static_cast<float>(c.cx), cy = static_cast<float>(c.cy);
  tbb::parallel_for(tbb::blocked_range<int>(0, depth.rows, 8), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v < r.end(); ++v) {
      const float* d = depth.ptr<float>(v);
      cv::Vec3f* p = points.ptr<cv::Vec3f>(v);
      for (int u = 0; u < depth.cols; ++u) {
        const float z = d[u];
        p[u] = is_valid_depth(z) ? cv::Vec3f((u - cx) * ifx * z, (v - cy) * ify * z, z)
                                 : cv::Vec3f(kNaN, kNaN, kNaN);
      }
    }
  });
  return points;
}

}  // namespace fdslam
