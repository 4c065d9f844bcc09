// full_resolution() against the pyramid cv::ORB builds: each level resized from the one before to
// round(size / 1.2^level) with cv::resize's pixel-centre convention.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "fdslam/features/orb_features.hpp"

namespace fdslam::features {
namespace {

/// Intensity-weighted centroid (pixel centres at integers).
cv::Point2f centroid(const cv::Mat& image) {
  const cv::Moments m = cv::moments(image);
  return {static_cast<float>(m.m10 / m.m00), static_cast<float>(m.m01 / m.m00)};
}

TEST(OrbFeatures, FullResolutionUndoesTheOrbPyramidScaling) {
  const cv::Size size(640, 480);
  const cv::Point2f truth(401.3f, 207.6f);  // far from the origin, so a wrong scale shows
  cv::Mat image(size, CV_32FC1);
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u) {
      const float du = u - truth.x, dv = v - truth.y;
      image.at<float>(v, u) = std::exp(-(du * du + dv * dv) / (2.0f * 8.0f * 8.0f));
    }
  ASSERT_NEAR(centroid(image).x, truth.x, 0.01);
  const float scale_factor = 1.2f;
  cv::Mat level = image;
  double raw_error = 0.0;
  for (int octave = 1; octave <= 7; ++octave) {
    const double s = std::pow(double(scale_factor), octave);
    const cv::Size level_size(cvRound(size.width / s), cvRound(size.height / s));
    cv::resize(level, level, level_size, 0, 0, cv::INTER_LINEAR);
    const cv::Point2f reported = centroid(level) * static_cast<float>(s);  // what cv::ORB reports
    const cv::Point2f pixel = full_resolution(reported, octave, scale_factor, size);
    EXPECT_NEAR(pixel.x, truth.x, 0.05) << "octave " << octave;
    EXPECT_NEAR(pixel.y, truth.y, 0.05) << "octave " << octave;
    raw_error = std::max(raw_error, double(cv::norm(reported - truth)));
  }
  EXPECT_GT(raw_error, 0.5);  // ORB's own coordinates are that far off: what full_resolution removes
  const cv::Point2f same = full_resolution({12.25f, 7.5f}, 0, scale_factor, size);  // octave 0: unchanged
  EXPECT_FLOAT_EQ(same.x, 12.25f);
  EXPECT_FLOAT_EQ(same.y, 7.5f);
}

}  // namespace
}  // namespace fdslam::features
