#include "fdslam/features/orb_features.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/features/feature_fields.hpp"

namespace fdslam::features {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_inputs(const cv::Mat& rgb, const cv::Mat& points) {
  if (rgb.type() != CV_8UC3) throw InputError("extract_features: the colour image must be CV_8UC3 (RGB)");
  if (points.type() != CV_32FC3) throw InputError("extract_features: the point image must be CV_32FC3");
  if (rgb.size() != points.size())
    throw InputError("extract_features: colour is " + std::to_string(rgb.cols) + "x" +
                     std::to_string(rgb.rows) + " but the point image is " + std::to_string(points.cols) +
                     "x" + std::to_string(points.rows));
}

/// The point at pixel (u, v) when its 3x3 neighbourhood is valid and flat enough in depth, else NaN.
Vec3 reliable_point(const cv::Mat& points, int u, int v, double max_spread) {
  const Vec3 invalid(kNaN, kNaN, kNaN);
  if (u < 1 || v < 1 || u >= points.cols - 1 || v >= points.rows - 1) return invalid;
  float z_min = std::numeric_limits<float>::infinity(), z_max = -z_min;
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) {
      const float z = points.at<cv::Vec3f>(v + dv, u + du)[2];
      if (!(z > 0.0f)) return invalid;  // NaN or non-positive
      z_min = std::min(z_min, z);
      z_max = std::max(z_max, z);
    }
  const cv::Vec3f p = points.at<cv::Vec3f>(v, u);
  if (z_max - z_min > max_spread * p[2]) return invalid;
  return {p[0], p[1], p[2]};
}

}  // namespace

cv::Point2f full_resolution(cv::Point2f pt, int octave, float scale_factor, cv::Size image) {
  const double s = std::pow(static_cast<double>(scale_factor), std::max(octave, 0));
  // cv::ORB's level size is round(size / s) (cvRound: to nearest even on ties), so its true scale per axis
  // is size / level size.
  const double sx = image.width / std::nearbyint(image.width / s);
  const double sy = image.height / std::nearbyint(image.height / s);
  return {static_cast<float>((pt.x / s + 0.5) * sx - 0.5), static_cast<float>((pt.y / s + 0.5) * sy - 0.5)};
}

std::size_t KeyframeFeatures::count_with_depth() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < size(); ++i) n += has_depth(i);
  return n;
}

double KeyframeFeatures::sigma_px(std::size_t i) const {
  return keypoint_sigma(keypoints[i].octave, scale_factor);
}

double keypoint_sigma(int octave, float scale_factor) {
  return std::pow(static_cast<double>(scale_factor), std::max(octave, 0));
}

int hamming(const cv::Mat& a, const cv::Mat& b) {
  return static_cast<int>(cv::norm(a, b, cv::NORM_HAMMING));
}

void OrbConfig::validate(const std::string& what) const {
  validate_fields(what, *this);
}

KeyframeFeatures extract_features(const cv::Mat& rgb, const cv::Mat& points, const OrbConfig& config) {
  config.validate("extract_features config");
  check_inputs(rgb, points);
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  const auto orb =
      cv::ORB::create(config.num_features, config.scale_factor, config.levels, config.edge_threshold, 0, 2,
                      cv::ORB::HARRIS_SCORE, 31, config.fast_threshold);
  KeyframeFeatures out;
  out.scale_factor = config.scale_factor;
  orb->detectAndCompute(grey, cv::noArray(), out.keypoints, out.descriptors);
  out.p_camera.reserve(out.keypoints.size());
  for (cv::KeyPoint& kp : out.keypoints) {
    kp.pt = full_resolution(kp.pt, kp.octave, config.scale_factor, grey.size());
    const int u = static_cast<int>(std::lround(kp.pt.x)), v = static_cast<int>(std::lround(kp.pt.y));
    out.p_camera.push_back(reliable_point(points, u, v, config.max_depth_spread));
  }
  return out;
}

}  // namespace fdslam::features
