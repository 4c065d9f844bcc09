#pragma once
// Uniform grid over an image's keypoints for radius queries (projective association searches a few pixels
// around each projected map point).
#include <vector>

#include <opencv2/core/types.hpp>

namespace fdslam::features {

class KeypointGrid {
 public:
  /// Buckets `keypoints` of a width x height image into cells of `cell` pixels.
  KeypointGrid(const std::vector<cv::KeyPoint>& keypoints, int width, int height, int cell = 16);

  /// Indices of the keypoints within `radius` pixels of (u, v), appended to `out` (cleared first).
  void query(double u, double v, double radius, std::vector<int>& out) const;

 private:
  const std::vector<cv::KeyPoint>& keypoints_;
  int cell_, cols_, rows_;
  std::vector<std::vector<int>> cells_;
};

}  // namespace fdslam::features
