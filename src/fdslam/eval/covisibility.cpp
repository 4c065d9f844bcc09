#include "fdslam/eval/covisibility.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "fdslam/core/error.hpp"
#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/eval/eval_fields.hpp"

namespace fdslam::eval {

namespace {

void check_depth(const cv::Mat& depth, const PinholeCamera& camera, const char* which) {
  if (depth.type() != CV_32FC1 || depth.cols != camera.width || depth.rows != camera.height)
    throw InputError(std::string("covisibility: the ") + which + " depth must be CV_32FC1 of " +
                     std::to_string(camera.width) + "x" + std::to_string(camera.height) + " pixels");
}

}  // namespace

void CovisibilityConfig::validate(const std::string& what) const {
  validate_fields(what, *this);
}

Covisibility covisibility(const cv::Mat& depth_reference, const cv::Mat& depth_source,
                          const PinholeCamera& camera, const Pose& T_reference_source,
                          const CovisibilityConfig& config) {
  config.validate("covisibility");
  check_depth(depth_reference, camera, "reference");
  check_depth(depth_source, camera, "source");
  // The depth buffer: per reference pixel the nearest warped source depth.
  const int W = camera.width, H = camera.height;
  std::vector<float> buffer(std::size_t(W) * H, std::numeric_limits<float>::infinity());
  const Mat3 R = T_reference_source.linear();
  const Vec3 t = T_reference_source.translation();
  for (int v = 0; v < H; ++v) {
    const float* row = depth_source.ptr<float>(v);
    for (int u = 0; u < W; ++u) {
      if (!is_valid_depth(row[u])) continue;
      const Vec3 p = R * camera.unproject(u, v, row[u]) + t;
      if (p.z() <= 0.0) continue;
      const Vec2 uv = camera.project(p);
      const long pu = std::lround(uv.x()), pv = std::lround(uv.y());
      if (pu < 0 || pv < 0 || pu >= W || pv >= H) continue;
      float& z = buffer[std::size_t(pv) * W + std::size_t(pu)];
      z = std::min(z, static_cast<float>(p.z()));
    }
  }
  // Reference pixels on a grid of step `cell`; each agrees when a buffer pixel within one pixel of it holds
  // its depth (warped points of a surface seen from farther away leave one-pixel holes).
  Covisibility result;
  for (int v = config.cell / 2; v < H; v += config.cell)
    for (int u = config.cell / 2; u < W; u += config.cell) {
      const float z = depth_reference.at<float>(v, u);
      if (!is_valid_depth(z)) continue;
      ++result.reference_points;
      bool agrees = false;
      for (int dv = -1; dv <= 1 && !agrees; ++dv)
        for (int du = -1; du <= 1 && !agrees; ++du) {
          const int x = u + du, y = v + dv;
          if (x >= 0 && y >= 0 && x < W && y < H)
            agrees = std::abs(buffer[std::size_t(y) * W + x] - z) < config.depth_tolerance;
        }
      result.agreeing_points += agrees;
    }
  return result;
}

}  // namespace fdslam::eval
