// Keyframe images kept compact or on disk: lossless, and damage is detected and named.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <limits>

#include <opencv2/core.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/pipeline/keyframe_images.hpp"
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

std::string error_of(const std::vector<std::uint8_t>& bytes) {
  try {
    decode_keyframe_images(bytes.data(), bytes.size(), "kf.bin");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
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
  std::vector<std::uint8_t> bad = good;
  bad[bad.size() / 2] ^= 0x5a;  // inside the zstd frame: its checksum or its structure fails
  EXPECT_NE(error_of(bad).find("kf.bin: corrupted"), std::string::npos) << error_of(bad);
  bad = good;
  bad.resize(bad.size() - 10);
  EXPECT_NE(error_of(bad).find("kf.bin: corrupted"), std::string::npos) << error_of(bad);
  bad = good;
  bad[0] = 'X';
  EXPECT_NE(error_of(bad).find("kf.bin: not keyframe images"), std::string::npos) << error_of(bad);
  bad = good;
  bad[4] = 9;  // the format version
  EXPECT_NE(error_of(bad).find("format version 9"), std::string::npos) << error_of(bad);
  bad = good;
  bad[8] = 0x7f;  // the colour image's rows
  EXPECT_NE(error_of(bad).find("sizes do not add up"), std::string::npos) << error_of(bad);
  EXPECT_NE(error_of({1, 2, 3}).find("not keyframe images"), std::string::npos);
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
  try {
    k.spill(nowhere);
    FAIL() << "spilled into a missing folder";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(nowhere), std::string::npos) << e.what();
  }
  EXPECT_EQ(k.state(), KeyframeImages::State::Compact) << "stays compact in memory";
  const std::string path = tmp / "kf.bin";
  k.spill(path);
  std::filesystem::remove(path);
  try {
    k.get();
    FAIL() << "read a removed file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fdslam::pipeline
