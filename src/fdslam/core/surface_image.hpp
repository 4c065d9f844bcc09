#pragma once
#include <cmath>
#include <cstddef>

#include <opencv2/core.hpp>

#include "fdslam/core/camera.hpp"

namespace fdslam {

/// A surface seen from one camera, as images: what a ray-cast of a TSDF model gives the tracker, and what
/// a depth frame gives after unprojection. All in the camera's frame (x right, y down, z forward), metres.
/// An invalid pixel has points(v, u)[0] = NaN (and normal NaN).
struct SurfaceImage {
  PinholeCamera camera;
  cv::Mat points;     ///< CV_32FC3, p_camera (m)
  cv::Mat normals;    ///< CV_32FC3, unit normals in the camera frame, pointing toward the camera
  cv::Mat intensity;  ///< CV_32FC1, grey level in [0, 1] (empty when the source has no colour)

  bool valid(int u, int v) const { return !std::isnan(points.at<cv::Vec3f>(v, u)[0]); }
  /// Number of valid pixels.
  std::size_t num_valid() const {
    std::size_t n = 0;
    for (int v = 0; v < points.rows; ++v) {
      const cv::Vec3f* p = points.ptr<cv::Vec3f>(v);
      for (int u = 0; u < points.cols; ++u) n += std::isnan(p[u][0]) ? 0 : 1;
    }
    return n;
  }
};

}  // namespace fdslam
