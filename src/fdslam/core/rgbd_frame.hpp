#pragma once
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/types.hpp"

namespace fdslam {

/// One RGB-D observation as the readers deliver it.
struct RgbdFrame {
  std::size_t index = 0;               ///< position in the sequence, from 0
  double timestamp = 0.0;              ///< seconds (the colour image's stamp)
  cv::Mat colour;                      ///< CV_8UC3, RGB order, same size as depth
  cv::Mat depth;                       ///< CV_32FC1, z-depth in metres, 0 = invalid
  std::optional<Pose> T_world_camera;  ///< ground truth where the data set has it
  std::string colour_path;             ///< source files, for messages
  std::string depth_path;
};

/// Whether a depth value (m) is a measurement: finite and > 0.
inline bool is_valid_depth(float z) {
  return z > 0.0f && std::isfinite(z);
}

/// Number of pixels with a valid (finite, > 0) depth.
std::size_t count_valid_depth(const cv::Mat& depth);

/// The camera-frame point of every pixel (CV_32FC3, metres) of a CV_32FC1 depth image seen by `camera`, NaN
/// where the depth is invalid. Rows in parallel.
cv::Mat points_from_depth(const cv::Mat& depth, const PinholeCamera& camera);

}  // namespace fdslam
