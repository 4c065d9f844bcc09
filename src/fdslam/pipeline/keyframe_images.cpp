#include "fdslam/pipeline/keyframe_images.hpp"

#include <array>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <zstd.h>

#include "fdslam/core/error.hpp"
#include "fdslam/io/binary_file.hpp"

namespace fdslam::pipeline {

namespace {

constexpr std::array<char, 4> kMagic = {'F', 'D', 'K', 'I'};
constexpr std::uint32_t kVersion = 1;
constexpr int kZstdLevel = 1;  // ~2 MB in a few ms; the background task encodes, readers decode
constexpr int kMaxSide = 1 << 15;

struct ImageShape {
  std::int32_t rows = 0, cols = 0, type = 0;
  std::size_t bytes() const { return std::size_t(rows) * std::size_t(cols) * CV_ELEM_SIZE(type); }
};
// magic, version, the two shapes, the raw size
constexpr std::size_t kHeaderBytes = 4 + 4 + 2 * 3 * 4 + 8;

ImageShape shape_of(const cv::Mat& m) {
  return m.empty() ? ImageShape{} : ImageShape{m.rows, m.cols, m.type()};
}

/// Byte b of every pixel, for b = 0 .. elemSize-1, into `out`.
void split_planes(const cv::Mat& m, std::uint8_t* out) {
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  const std::size_t n = c.total(), e = c.elemSize();
  for (std::size_t b = 0; b < e; ++b)
    for (std::size_t i = 0; i < n; ++i) out[b * n + i] = c.data[i * e + b];
}

cv::Mat join_planes(const ImageShape& s, const std::uint8_t* in) {
  if (s.rows == 0) return {};
  cv::Mat m(s.rows, s.cols, s.type);
  const std::size_t n = m.total(), e = m.elemSize();
  for (std::size_t b = 0; b < e; ++b)
    for (std::size_t i = 0; i < n; ++i) m.data[i * e + b] = in[b * n + i];
  return m;
}

template <class T>
void put(std::uint8_t*& p, T v) {
  std::memcpy(p, &v, sizeof(T));
  p += sizeof(T);
}

template <class T>
T take(const std::uint8_t*& p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  p += sizeof(T);
  return v;
}

bool valid(const ImageShape& s, int type) {
  if (s.rows == 0 && s.cols == 0 && s.type == 0) return true;  // no image
  return s.type == type && s.rows > 0 && s.cols > 0 && s.rows <= kMaxSide && s.cols <= kMaxSide;
}

}  // namespace

std::vector<std::uint8_t> encode_keyframe_images(const KeyframeImages::Images& images) {
  const ImageShape colour = shape_of(images.colour), depth = shape_of(images.depth);
  const std::size_t raw_bytes = colour.bytes() + depth.bytes();
  std::vector<std::uint8_t> raw(raw_bytes);
  if (colour.rows) split_planes(images.colour, raw.data());
  if (depth.rows) split_planes(images.depth, raw.data() + colour.bytes());
  std::vector<std::uint8_t> out(kHeaderBytes + ZSTD_compressBound(raw_bytes));
  std::uint8_t* p = out.data();
  std::memcpy(p, kMagic.data(), kMagic.size());
  p += kMagic.size();
  put(p, kVersion);
  for (const ImageShape& s : {colour, depth}) {
    put(p, s.rows);
    put(p, s.cols);
    put(p, s.type);
  }
  put(p, std::uint64_t(raw_bytes));
  ZSTD_CCtx* ctx = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_compressionLevel, kZstdLevel);
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_checksumFlag, 1);  // a spilled file damaged on disk is detected
  const std::size_t n = ZSTD_compress2(ctx, p, out.size() - kHeaderBytes, raw.data(), raw_bytes);
  ZSTD_freeCCtx(ctx);
  if (ZSTD_isError(n))
    throw std::runtime_error(std::string("keyframe images: zstd: ") + ZSTD_getErrorName(n));
  out.resize(kHeaderBytes + n);
  out.shrink_to_fit();  // kept in memory: the compressor's bound is near the raw size
  return out;
}

KeyframeImages::Images decode_keyframe_images(const std::uint8_t* data, std::size_t size,
                                              const std::string& what) {
  if (size < kHeaderBytes || std::memcmp(data, kMagic.data(), kMagic.size()) != 0)
    throw InputError(what + ": not keyframe images (no header)");
  const std::uint8_t* p = data + kMagic.size();
  const auto version = take<std::uint32_t>(p);
  if (version != kVersion)
    throw InputError(what + ": keyframe images of format version " + std::to_string(version) +
                     ", this build reads " + std::to_string(kVersion));
  ImageShape shapes[2];
  for (ImageShape& s : shapes) {
    s.rows = take<std::int32_t>(p);
    s.cols = take<std::int32_t>(p);
    s.type = take<std::int32_t>(p);
  }
  const auto raw_bytes = take<std::uint64_t>(p);
  if (!valid(shapes[0], CV_8UC3) || !valid(shapes[1], CV_32FC1) ||
      raw_bytes != shapes[0].bytes() + shapes[1].bytes())
    throw InputError(what + ": corrupted (keyframe image sizes do not add up)");
  std::vector<std::uint8_t> raw(raw_bytes);
  const std::size_t n = ZSTD_decompress(raw.data(), raw.size(), p, size - kHeaderBytes);
  if (ZSTD_isError(n) || n != raw_bytes)
    throw InputError(what + ": corrupted (the keyframe images do not decompress" +
                     (ZSTD_isError(n) ? std::string(": ") + ZSTD_getErrorName(n) : std::string()) + ")");
  return {join_planes(shapes[0], raw.data()), join_planes(shapes[1], raw.data() + shapes[0].bytes())};
}

KeyframeImages::KeyframeImages(cv::Mat colour, cv::Mat depth)
    : images_{std::move(colour), std::move(depth)} {}

KeyframeImages::~KeyframeImages() {
  if (file_.empty()) return;
  std::error_code ec;
  std::filesystem::remove(file_, ec);  // its own file; nothing to report if it is gone
}

KeyframeImages::Images KeyframeImages::get() const {
  const std::lock_guard lock(mutex_);
  if (resident_) return images_;
  if (!bytes_.empty()) return decode_keyframe_images(bytes_.data(), bytes_.size(), "compact keyframe images");
  const std::vector<std::uint8_t> bytes = io::read_binary_file(file_);
  return decode_keyframe_images(bytes.data(), bytes.size(), file_);
}

void KeyframeImages::compact() {
  const std::lock_guard lock(mutex_);
  if (!resident_) return;
  bytes_ = encode_keyframe_images(images_);  // under the lock: a few ms, and readers of old ones are rare
  images_ = {};
  resident_ = false;
}

void KeyframeImages::spill(const std::string& path) {
  compact();
  const std::lock_guard lock(mutex_);
  if (bytes_.empty()) return;  // on disk already
  io::write_binary_file_atomically(path, bytes_);
  file_ = path;
  std::vector<std::uint8_t>().swap(bytes_);  // swap: `= {}` would keep the capacity
}

KeyframeImages::State KeyframeImages::state() const {
  const std::lock_guard lock(mutex_);
  return resident_ ? State::Resident : !bytes_.empty() ? State::Compact : State::OnDisk;
}

std::size_t KeyframeImages::memory_bytes() const {
  const std::lock_guard lock(mutex_);
  if (!resident_) return bytes_.capacity();
  return images_.colour.total() * images_.colour.elemSize() +
         images_.depth.total() * images_.depth.elemSize();
}

}  // namespace fdslam::pipeline
