#include "fdslam/io/image_io.hpp"

#include <cmath>
#include <filesystem>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/io/binary_file.hpp"

namespace fdslam::io {
namespace {

void require_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": image file not found");
}

/// A JPEG (starts with the SOI marker FF D8) whose data ends without the EOI marker FF D9: libjpeg decodes
/// it partially (grey below the cut) and only prints "Premature end of JPEG file", without the name.
bool truncated_jpeg(const std::vector<unsigned char>& bytes) {
  if (bytes.size() < 4 || bytes[0] != 0xFF || bytes[1] != 0xD8) return false;
  std::size_t end = bytes.size();
  while (end > 2 && bytes[end - 1] == 0x00) --end;  // some writers pad
  return !(bytes[end - 2] == 0xFF && bytes[end - 1] == 0xD9);
}

/// Decodes the bytes of an image file (`what` names it in messages).
cv::Mat decode_or_throw(const std::vector<std::uint8_t>& bytes, int flags, const std::string& path) {
  if (truncated_jpeg(bytes)) throw InputError(path + ": truncated JPEG (no end-of-image marker)");
  cv::Mat image;
  try {
    image = bytes.empty() ? cv::Mat() : cv::imdecode(bytes, flags);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot decode image (" + e.what() + ")");
  }
  if (image.empty()) throw InputError(path + ": cannot decode image (corrupt, truncated or unknown format)");
  return image;
}

/// Metres as 16-bit units: round(depth * depth_scale); invalid / out-of-range -> 0.
cv::Mat depth_units(const cv::Mat& depth_m, double depth_scale) {
  cv::Mat raw(depth_m.size(), CV_16UC1);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* in = depth_m.ptr<float>(v);
    uint16_t* out = raw.ptr<uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const double r = std::isfinite(in[u]) && in[u] > 0.0f ? std::round(in[u] * depth_scale) : 0.0;
      out[u] = (r >= 1.0 && r < 65535.0) ? static_cast<uint16_t>(r) : 0;
    }
  }
  return raw;
}

std::vector<std::uint8_t> png_or_throw(const cv::Mat& image, const std::string& what) {
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 1}))
    throw InputError(what + ": cannot be encoded as PNG");
  return bytes;
}

cv::Mat bgr_of(const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

void imwrite_or_throw(const std::string& path, const cv::Mat& image, const std::vector<int>& params) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image, params);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot write image (" + e.what() + ")");
  }
  if (!ok) throw InputError(path + ": cannot write image");
}

}  // namespace

cv::Mat read_colour(const std::string& path) {
  require_file(path);
  return decode_colour(read_binary_file(path), path);
}

cv::Mat decode_colour(const std::vector<std::uint8_t>& bytes, const std::string& path) {
  cv::Mat bgr = decode_or_throw(bytes, cv::IMREAD_COLOR, path);
  if (bgr.depth() != CV_8U) throw InputError(path + ": colour image must have 8 bits per channel");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

cv::Mat read_depth(const std::string& path, double depth_scale) {
  require_file(path);
  return decode_depth(read_binary_file(path), depth_scale, path);
}

cv::Mat decode_depth(const std::vector<std::uint8_t>& bytes, double depth_scale, const std::string& path) {
  const cv::Mat raw = decode_or_throw(bytes, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE, path);
  if (raw.type() != CV_16UC1)
    throw InputError(path + ": depth image must be single-channel 16-bit (found " +
                     std::to_string(raw.channels()) + " channel(s) of " +
                     std::to_string(8 * raw.elemSize1()) + " bits)");
  cv::Mat depth(raw.size(), CV_32FC1);
  const float inv_scale = static_cast<float>(1.0 / depth_scale);
  for (int v = 0; v < raw.rows; ++v) {
    const uint16_t* in = raw.ptr<uint16_t>(v);
    float* out = depth.ptr<float>(v);
    for (int u = 0; u < raw.cols; ++u) out[u] = (in[u] == 0 || in[u] == 65535) ? 0.0f : in[u] * inv_scale;
  }
  return depth;
}

void write_colour(const std::string& path, const cv::Mat& rgb) {
  imwrite_or_throw(path, bgr_of(rgb),
                   {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY,
                    cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY, cv::IMWRITE_JPEG_QUALITY, 95});
}

void write_depth(const std::string& path, const cv::Mat& depth_m, double depth_scale) {
  imwrite_or_throw(path, depth_units(depth_m, depth_scale), {cv::IMWRITE_PNG_COMPRESSION, 1});
}

std::vector<std::uint8_t> encode_colour_png(const cv::Mat& rgb, const std::string& what) {
  return png_or_throw(bgr_of(rgb), what);
}

std::vector<std::uint8_t> encode_depth_png(const cv::Mat& depth_m, double depth_scale,
                                           const std::string& what) {
  return png_or_throw(depth_units(depth_m, depth_scale), what);
}

}  // namespace fdslam::io
