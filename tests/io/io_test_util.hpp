#pragma once
// Helpers for the io tests: synthetic images and text files (InputError checks: input_error.hpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <functional>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fdslam/core/error.hpp"
#include "input_error.hpp"

namespace fdslam::testing {

/// A colour image whose pixels encode (u, v, seed) so a mix-up of frames or channels shows.
inline cv::Mat make_colour(int width, int height, int seed) {
  cv::Mat rgb(height, width, CV_8UC3);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uint8_t>(u + seed), static_cast<uint8_t>(v),
                                          static_cast<uint8_t>(10 * seed + 1));
  return rgb;
}

/// A depth image in metres: `metres` everywhere except a zero (invalid) left column.
inline cv::Mat make_depth(int width, int height, float metres) {
  cv::Mat depth(height, width, CV_32FC1, cv::Scalar(metres));
  depth.col(0).setTo(0.0f);
  return depth;
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

/// Writes a raw 16-bit depth PNG (for values write_depth cannot produce, such as 65535).
inline void write_raw_depth(const std::string& path, const cv::Mat& raw16) {
  ASSERT_EQ(raw16.type(), CV_16UC1);
  ASSERT_TRUE(cv::imwrite(path, raw16)) << path;
}

}  // namespace fdslam::testing
