#pragma once
// ORB features of a keyframe with 3-D points from a depth source (for fdslam: the ray-cast of the keyframe's
// sub-map, which is denoised by fusion and holds depth where the raw frame has holes).
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fdslam/core/types.hpp"

namespace fdslam::features {

struct OrbConfig {
  int num_features = 1000;    ///< ORB-SLAM uses 1000 at 640x480
  float scale_factor = 1.2f;  ///< between pyramid levels (octaves); keypoint sigma = scale_factor^octave px
  int levels = 8;
  int fast_threshold = 20;
  int edge_threshold = 19;  ///< border (px) without features; OpenCV's default 31 wastes the image edge
  /// A keypoint's depth is kept only when its 3x3 neighbourhood in the point image is valid and spans at
  /// most this fraction of its depth: corners of objects sit on depth edges, where the nearest pixel's depth
  /// may belong to either side.
  double max_depth_spread = 0.03;

  /// Throws InputError naming `what` (its prefix, e.g. "backend.orb") and the field for values that cannot
  /// work.
  void validate(const std::string& what) const;
};

/// Keypoints, descriptors and 3-D points of one image. Index i refers to the same feature in all three.
struct KeyframeFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;         ///< CV_8UC1, one 32-byte ORB descriptor per row
  std::vector<Vec3> p_camera;  ///< metres, camera frame; NaN where the depth is missing or unreliable
  float scale_factor = 1.2f;   ///< of the detector's pyramid: keypoint sigma = scale_factor^octave px

  std::size_t size() const { return keypoints.size(); }
  bool has_depth(std::size_t i) const { return !std::isnan(p_camera[i].x()); }
  Vec2 pixel(std::size_t i) const { return {keypoints[i].pt.x, keypoints[i].pt.y}; }
  /// Keypoint standard deviation (px) from its octave.
  double sigma_px(std::size_t i) const;
  /// z-depth (m) of keypoint i; NaN without depth.
  double depth(std::size_t i) const { return p_camera[i].z(); }
  std::size_t count_with_depth() const;
};

/// The full-resolution pixel (pixel centres at integers) of a keypoint that cv::ORB found at `octave` in an
/// image of size `image`. ORB reports its level coordinates times s = scale_factor^octave, but it resizes
/// its pyramid with pixel centres aligned, to round(size / s): level pixel x is centred at full-resolution
/// (x + 0.5) size / round(size / s) - 0.5. ORB's own coordinates at 640x480 are off by 0.1-0.5 px at octave
/// 1 and up to 2 px at octave 6, growing across the image like a wrong focal length per octave.
cv::Point2f full_resolution(cv::Point2f pt, int octave, float scale_factor, cv::Size image);
/// Pixel standard deviation of a keypoint detected at pyramid level `octave`.
double keypoint_sigma(int octave, float scale_factor);

/// Hamming distance of two 32-byte ORB descriptors (rows of a CV_8UC1 matrix).
int hamming(const cv::Mat& a, const cv::Mat& b);

/// Detects ORB on `rgb` (CV_8UC3, RGB order) and looks up each keypoint's point in `points` (CV_32FC3,
/// p_camera in metres, NaN = invalid, the same size as rgb) at the nearest pixel. Throws InputError for
/// images of the wrong type or size. Thread-safe (no shared state).
KeyframeFeatures extract_features(const cv::Mat& rgb, const cv::Mat& points, const OrbConfig& config = {});

}  // namespace fdslam::features
