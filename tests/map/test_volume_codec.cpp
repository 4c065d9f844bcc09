// Saved volumes (issue 19): every codec gives the volume back bit for bit, and bytes that are not exactly a
// volume of this format version are refused with a message naming them.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "fdslam/core/error.hpp"
#include "fdslam/io/binary_file.hpp"
#include "fdslam/map/volume_codec.hpp"
#include "test_data.hpp"
#include "volume_test_util.hpp"

namespace fdslam::map {
namespace {

using testing::AnalyticScene;
using testing::expect_same_volume;
using testing::fused_scene;
using testing::look_at;
using testing::small_camera;

TEST(VolumeCodec, EveryCodecGivesTheVolumeBackBitForBit) {
  const TsdfVolume volume = fused_scene();
  ASSERT_GT(volume.num_blocks(), 100u);
  for (const VolumeCodec codec : {VolumeCodec::None, VolumeCodec::Lz4, VolumeCodec::Zstd})
    for (const bool shuffle : {false, true}) {
      SCOPED_TRACE("codec " + std::to_string(int(codec)) + (shuffle ? " shuffled" : ""));
      const auto bytes = encode_volume(volume, {codec, 1, shuffle});
      if (codec != VolumeCodec::None) {
        EXPECT_LT(bytes.size(), volume.num_blocks() * sizeof(VoxelBlock) / 2);
      }
      const TsdfVolume back = decode_volume(bytes.data(), bytes.size(), "test");
      expect_same_volume(volume, back);
    }
  // The ray-cast of the decoded volume is the original's.
  const TsdfVolume back = [&] {
    const auto bytes = encode_volume(volume);
    return decode_volume(bytes.data(), bytes.size(), "test");
  }();
  const PinholeCamera camera = small_camera(160, 120);
  const Pose T = look_at(Vec3(0.05, 0.0, -0.3), AnalyticScene{}.centre);
  const SurfaceImage a = volume.raycast(camera, T), b = back.raycast(camera, T);
  ASSERT_GT(a.num_valid(), 1000u);
  EXPECT_EQ(a.num_valid(), b.num_valid());
  EXPECT_EQ(cv::norm(a.points, b.points, cv::NORM_INF), 0.0);
}

TEST(VolumeCodec, AnEmptyVolumeAndTheStoredSettingsComeBack) {
  TsdfConfig config;
  config.voxel_size = 0.02;
  config.truncation = 0.06;
  config.max_weight = 100.0;
  const auto bytes = encode_volume(TsdfVolume(config));
  TsdfConfig reader;
  reader.max_depth = 3.0;  // the reader's integration range is kept
  const TsdfVolume back = decode_volume(bytes.data(), bytes.size(), "empty", reader);
  EXPECT_EQ(back.num_blocks(), 0u);
  EXPECT_EQ(back.config().voxel_size, 0.02);
  EXPECT_EQ(back.config().truncation, 0.06);
  EXPECT_EQ(back.config().max_weight, 100.0);
  EXPECT_EQ(back.config().max_depth, 3.0);
}

/// The InputError message of decoding `bytes`, or "" when it decodes.
std::string decode_error(const std::vector<std::uint8_t>& bytes) {
  try {
    decode_volume(bytes.data(), bytes.size(), "submap_3.tsdf");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(VolumeCodec, BytesThatAreNotExactlyAVolumeAreRefusedAndNamed) {
  const auto good = encode_volume(fused_scene());
  const auto has = [](const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
  };
  EXPECT_TRUE(has(decode_error({}), "submap_3.tsdf: not an fdslam TSDF volume"));
  std::vector<std::uint8_t> text(good.size(), 'x');
  EXPECT_TRUE(has(decode_error(text), "not an fdslam TSDF volume"));

  auto newer = good;
  newer[8] = 2;  // the format version field
  EXPECT_TRUE(has(decode_error(newer), "written in volume format version 2; this build reads version 1 only"))
      << decode_error(newer);

  auto truncated = good;
  truncated.resize(good.size() - 1);
  EXPECT_TRUE(has(decode_error(truncated), "truncated (" + std::to_string(good.size() - 1) + " of " +
                                               std::to_string(good.size()) + " bytes)"))
      << decode_error(truncated);
  auto longer = good;
  longer.push_back(0);
  EXPECT_TRUE(has(decode_error(longer), "1 bytes after the volume's end")) << decode_error(longer);

  for (const std::size_t at : {std::size_t{30}, good.size() / 2, good.size() - 1}) {  // header, payload
    auto corrupted = good;
    corrupted[at] ^= 0x10;
    EXPECT_TRUE(has(decode_error(corrupted), "submap_3.tsdf: corrupted (checksum mismatch)"))
        << at << ": " << decode_error(corrupted);
  }
}

TEST(VolumeCodec, FilesAreWrittenWholeAndReadBackOrNamed) {
  fdslam::testing::TempDir dir;
  const TsdfVolume volume = fused_scene();
  const std::string path = dir / "submap_0.tsdf";
  write_volume_file(volume, path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  expect_same_volume(volume, read_volume_file(path));
  try {
    read_volume_file(dir / "missing.tsdf");
    ADD_FAILURE() << "a missing file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.tsdf: file not found"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fdslam::map
