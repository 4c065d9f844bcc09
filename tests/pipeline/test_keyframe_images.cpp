// Keyframe images kept compact or on disk: lossless, and damage is detected and named.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <limits>

#include <opencv2/core.hpp>

#include "fdslam/pipeline/keyframe_images.hpp"
#include "input_error.hpp"
#include "test_data.hpp"

namespace fdslam::pipeline {
namespace {

KeyframeImages::Images some_images() {
  cv::Mat colour(48, 64, CV_8UC3), depth(48, 64, CV_32FC1);
  cv::randu(colour, 0, 256);
  cv::randu(depth, 0.3f, 4.0f);
  depth.at<float>(3, 5) = 0.0f;  // no depth
  depth.at<float>(7, 9) = std::numeric_limits<float>::quiet_NaN();
  return {colour, depth};
}

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;  // NaN == NaN here
}

TEST(KeyframeImages, TheCompactFormIsLossless) {
  const KeyframeImages::Images in = some_images();
  const std::vector<std::uint8_t> bytes = encode_keyframe_images(in);
  EXPECT_LT(bytes.size(), in.colour.total() * 3 + in.depth.total() * 4 + 64);
  const KeyframeImages::Images out = decode_keyframe_images(bytes.data(), bytes.size(), "kf");
  EXPECT_TRUE(same_bytes(in.colour, out.colour));
  EXPECT_TRUE(same_bytes(in.depth, out.depth));
  // Either image may be missing.
  const std::vector<std::uint8_t> only_depth = encode_keyframe_images({cv::Mat(), in.depth});
  const KeyframeImages::Images d = decode_keyframe_images(only_depth.data(), only_depth.size(), "kf");
  EXPECT_TRUE(d.colour.empty());
  EXPECT_TRUE(same_bytes(in.depth, d.depth));
}

TEST(KeyframeImages, DamagedBytesAreNamedNeverDecodedWrongly) {
  const std::vector<std::uint8_t> good = encode_keyframe_images(some_images());
  std::vector<std::uint8_t> bad;
  const auto decode = [&] { decode_keyframe_images(bad.data(), bad.size(), "kf.bin"); };
  bad = good;
  bad[bad.size() / 2] ^= 0x5a;  // inside the zstd frame: its checksum or its structure fails
  EXPECT_INPUT_ERROR(decode(), "kf.bin: corrupted");
  bad = good;
  bad.resize(bad.size() - 10);
  EXPECT_INPUT_ERROR(decode(), "kf.bin: corrupted");
  bad = good;
  bad[0] = 'X';
  EXPECT_INPUT_ERROR(decode(), "kf.bin: not keyframe images");
  bad = good;
  bad[4] = 9;  // the format version
  EXPECT_INPUT_ERROR(decode(), "format version 9");
  bad = good;
  bad[8] = 0x7f;  // the colour image's rows
  EXPECT_INPUT_ERROR(decode(), "sizes do not add up");
  bad = {1, 2, 3};
  EXPECT_INPUT_ERROR(decode(), "not keyframe images");
}

TEST(KeyframeImages, CompactAndOnDiskGiveTheImagesBackAndTheFileGoesWithTheHandle) {
  const KeyframeImages::Images in = some_images();
  fdslam::testing::TempDir tmp;
  const std::string path = tmp / "kf.bin";
  {
    KeyframeImages k(in.colour, in.depth);
    EXPECT_EQ(k.state(), KeyframeImages::State::Resident);
    EXPECT_EQ(k.memory_bytes(), in.colour.total() * 3 + in.depth.total() * 4);
    EXPECT_EQ(k.get().colour.data, in.colour.data) << "resident: the pixels are shared";
    k.compact();
    EXPECT_EQ(k.state(), KeyframeImages::State::Compact);
    EXPECT_EQ(k.memory_bytes(), encode_keyframe_images(in).size());
    EXPECT_TRUE(same_bytes(k.get().depth, in.depth));
    k.spill(path);
    EXPECT_EQ(k.state(), KeyframeImages::State::OnDisk);
    EXPECT_EQ(k.memory_bytes(), 0u);
    EXPECT_TRUE(std::filesystem::exists(path));
    EXPECT_TRUE(same_bytes(k.get().colour, in.colour));
    EXPECT_TRUE(same_bytes(k.get().depth, in.depth));
  }
  EXPECT_FALSE(std::filesystem::exists(path)) << "removed with the handle";
}

TEST(KeyframeImages, ASpillThatCannotBeWrittenOrReadBackIsNamed) {
  const KeyframeImages::Images in = some_images();
  fdslam::testing::TempDir tmp;
  KeyframeImages k(in.colour, in.depth);
  const std::string nowhere = tmp / "missing/folder/kf.bin";
  EXPECT_INPUT_ERROR(k.spill(nowhere), nowhere);
  EXPECT_EQ(k.state(), KeyframeImages::State::Compact) << "stays compact in memory";
  const std::string path = tmp / "kf.bin";
  k.spill(path);
  std::filesystem::remove(path);
  EXPECT_INPUT_ERROR(k.get(), path);
}

}  // namespace
}  // namespace fdslam::pipeline
