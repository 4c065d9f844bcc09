#pragma once
// Reading and writing the image files of RGB-D data sets, with errors that name the file.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace fdslam::io {

/// Reads a colour image (PNG / JPEG) as CV_8UC3 in RGB order. Grey images are expanded to three channels.
/// Throws InputError naming the file when it is missing, unreadable or corrupt.
cv::Mat read_colour(const std::string& path);
/// Reads a 16-bit depth PNG and converts it to metres: depth = raw / depth_scale; raw values 0 and 65535
/// are invalid (0 in the output). Throws InputError naming the file when it is missing, corrupt or not a
/// single-channel 16-bit image.
cv::Mat read_depth(const std::string& path, double depth_scale);
/// Writes RGB CV_8UC3 as PNG (fast compression) or JPEG by extension.
void write_colour(const std::string& path, const cv::Mat& rgb);
/// Writes metres as a 16-bit PNG with raw = round(depth * depth_scale); invalid / out-of-range -> 0.
void write_depth(const std::string& path, const cv::Mat& depth_m, double depth_scale);

/// The same in memory (saved maps checksum their files): read_colour / read_depth of a file's bytes, and
/// PNG bytes of write_colour / write_depth. `what` names the image in messages.
cv::Mat decode_colour(const std::vector<std::uint8_t>& bytes, const std::string& what);
cv::Mat decode_depth(const std::vector<std::uint8_t>& bytes, double depth_scale, const std::string& what);
std::vector<std::uint8_t> encode_colour_png(const cv::Mat& rgb, const std::string& what);
std::vector<std::uint8_t> encode_depth_png(const cv::Mat& depth_m, double depth_scale,
                                           const std::string& what);

}  // namespace fdslam::io
