#include "fdslam/features/keypoint_grid.hpp"

#include <algorithm>
#include <cmath>

namespace fdslam::features {

KeypointGrid::KeypointGrid(const std::vector<cv::KeyPoint>& keypoints, int width, int height, int cell)
    : keypoints_(keypoints),
      cell_(cell),
      cols_((width + cell - 1) / cell),
      rows_((height + cell - 1) / cell),
      cells_(static_cast<std::size_t>(cols_ * rows_)) {
  for (int i = 0; i < static_cast<int>(keypoints.size()); ++i) {
    const int cx = std::clamp(static_cast<int>(keypoints[i].pt.x) / cell_, 0, cols_ - 1);
    const int cy = std::clamp(static_cast<int>(keypoints[i].pt.y) / cell_, 0, rows_ - 1);
    cells_[static_cast<std::size_t>(cy * cols_ + cx)].push_back(i);
  }
}

void KeypointGrid::query(double u, double v, double radius, std::vector<int>& out) const {
  out.clear();
  const int x0 = std::max(0, static_cast<int>(std::floor((u - radius) / cell_)));
  const int x1 = std::min(cols_ - 1, static_cast<int>(std::floor((u + radius) / cell_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((v - radius) / cell_)));
  const int y1 = std::min(rows_ - 1, static_cast<int>(std::floor((v + radius) / cell_)));
  const double r2 = radius * radius;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      for (const int i : cells_[static_cast<std::size_t>(y * cols_ + x)]) {
        const double du = keypoints_[i].pt.x - u, dv = keypoints_[i].pt.y - v;
        if (du * du + dv * dv <= r2) out.push_back(i);
      }
}

}  // namespace fdslam::features
