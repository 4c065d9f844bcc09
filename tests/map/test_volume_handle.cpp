// Compact and spilled volumes (issue 19, bounded memory): a volume compacted or spilled to disk comes back
// bit for bit when pinned, a pinned volume is never freed, writing drops the stale copies, and readers on
// several threads share one decoded volume.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "fdslam/core/error.hpp"
#include "fdslam/map/block_hash.hpp"
#include "fdslam/map/volume_handle.hpp"
#include "test_data.hpp"
#include "volume_test_util.hpp"

namespace fdslam::map {
namespace {

using testing::expect_same_volume;
using testing::fused_scene;

TEST(VolumeHandle, ACompactOrSpilledVolumeComesBackBitForBit) {
  TsdfVolume volume = fused_scene();
  const auto raw = encode_volume(volume, {VolumeCodec::None, 0, false});
  const TsdfVolume reference = decode_volume(raw.data(), raw.size(), "copy");  // the same pool order
  VolumeHandle handle(std::move(volume));
  const std::size_t resident = handle.memory_bytes();
  EXPECT_EQ(handle.state(), VolumeHandle::State::Resident);
  ASSERT_TRUE(handle.compact());
  EXPECT_EQ(handle.state(), VolumeHandle::State::Compact);
  std::cout << "resident " << resident << " bytes (payload " << raw.size() << "), compact "
            << handle.memory_bytes() << "\n";
  // The analytic scene's smooth voxels hardly repeat byte for byte (lz4: ~1.0x of the payload); RedKitchen
  // sub-maps compact to ~0.28x (docs/records/map_storage.md). Here only the unused pool capacity goes.
  EXPECT_LT(handle.memory_bytes(), resident);
  // What it holds is the encoded bytes, not the compressor's worst-case buffer.
  EXPECT_EQ(handle.memory_bytes(), encode_volume(reference, VolumeHandle::default_codec()).size());
  expect_same_volume(reference, *handle.pin());

  fdslam::testing::TempDir tmp;
  const std::string file = tmp / "spill/volume_0.tsdf";
  std::filesystem::create_directories(tmp / "spill");
  ASSERT_TRUE(handle.spill(file));
  EXPECT_EQ(handle.state(), VolumeHandle::State::OnDisk);
  EXPECT_EQ(handle.memory_bytes(), 0u);
  EXPECT_TRUE(std::filesystem::exists(file));
  {
    const auto pinned = handle.pin();
    expect_same_volume(reference, *pinned);
    EXPECT_EQ(handle.state(), VolumeHandle::State::Resident);
  }
  EXPECT_EQ(handle.state(), VolumeHandle::State::OnDisk) << "cold: freed when the last pin went";
  // Warm again, it stays resident after reading; unchanged since it was spilled, freeing it again writes
  // nothing and keeps the file.
  handle.keep_resident();
  expect_same_volume(reference, *handle.pin());
  EXPECT_EQ(handle.state(), VolumeHandle::State::Resident);
  ASSERT_TRUE(handle.compact());
  EXPECT_EQ(handle.state(), VolumeHandle::State::OnDisk);
  expect_same_volume(reference, *handle.pin());
}

TEST(VolumeHandle, AHandleOnEncodedBytesDecodesOnlyWhenPinned) {
  const TsdfVolume reference = fused_scene();
  VolumeHandle handle(encode_volume(reference), "submap_0.tsdf", reference.config());
  EXPECT_EQ(handle.state(), VolumeHandle::State::Compact);
  EXPECT_TRUE(handle.cold());
  expect_same_volume(reference, *handle.pin());
  EXPECT_EQ(handle.state(), VolumeHandle::State::Compact);
  std::vector<std::uint8_t> garbage(64, 7);
  VolumeHandle bad(garbage, "submap_1.tsdf", reference.config());
  try {
    (void)bad.pin();
    FAIL() << "bad bytes were decoded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("submap_1.tsdf"), std::string::npos) << e.what();
  }
}

TEST(VolumeHandle, APinnedVolumeIsNotFreed) {
  VolumeHandle handle(fused_scene());
  {
    const std::shared_ptr<const TsdfVolume> pinned = handle.pin();
    const std::shared_ptr<const TsdfVolume> copy = pinned;
    EXPECT_FALSE(handle.compact());
    fdslam::testing::TempDir tmp;
    EXPECT_FALSE(handle.spill(tmp / "v.tsdf"));
    EXPECT_EQ(handle.state(), VolumeHandle::State::Resident);
    EXPECT_GT(copy->num_blocks(), 0u);
  }
  EXPECT_EQ(handle.state(), VolumeHandle::State::Compact) << "freed when the last pin went";
  EXPECT_TRUE(handle.compact());
}

TEST(VolumeHandle, WritingDropsTheStaleCopies) {
  fdslam::testing::TempDir tmp;
  const std::string file = tmp / "v.tsdf";
  VolumeHandle handle(fused_scene());
  ASSERT_TRUE(handle.spill(file));
  TsdfVolume& volume = handle.writable();  // back from disk, then changed
  const std::size_t before = volume.num_blocks();
  volume.write_blocks({{pack_block(100, 100, 100)}}, [](VoxelBlock&, const Eigen::Vector3i&, std::size_t) {});
  ASSERT_EQ(volume.num_blocks(), before + 1);
  ASSERT_TRUE(handle.compact());  // encoded again: the file is stale
  EXPECT_EQ(handle.state(), VolumeHandle::State::Compact);
  EXPECT_EQ(handle.pin()->num_blocks(), before + 1);
  ASSERT_TRUE(handle.spill(file));
  EXPECT_EQ(handle.pin()->num_blocks(), before + 1);
}

TEST(VolumeHandle, TheSpillFileGoesWithTheHandle) {
  fdslam::testing::TempDir tmp;
  const std::string file = tmp / "v.tsdf";
  {
    VolumeHandle handle(fused_scene());
    ASSERT_TRUE(handle.spill(file));
    EXPECT_TRUE(std::filesystem::exists(file));
  }
  EXPECT_FALSE(std::filesystem::exists(file));
}

// Readers on four threads pin, ray-cast and let go while another thread compacts over and over: each
// ray-cast sees the whole volume (the same valid pixels as the reference's), and once the last reader has
// let go the cold volume is freed (whether or not a compact() call found it unpinned: under load the
// readers may hold it every time).
TEST(VolumeHandle, ConcurrentReadersAndCompactionAgree) {
  const TsdfVolume reference = fused_scene();
  const PinholeCamera camera = testing::small_camera(80, 60);
  const Pose T = testing::look_at(Vec3(0.0, 0.0, -0.3), testing::AnalyticScene{}.centre);
  const std::size_t valid = reference.raycast(camera, T).num_valid();
  ASSERT_GT(valid, 100u);
  VolumeHandle handle(fused_scene());
  std::atomic<bool> stop{false};
  std::atomic<int> mismatches{0};
  std::thread compactor([&] {
    do {
      handle.compact();
    } while (!stop);
  });
  std::vector<std::thread> readers;
  for (int r = 0; r < 4; ++r)
    readers.emplace_back([&] {
      for (int i = 0; i < 25; ++i) mismatches += handle.pin()->raycast(camera, T).num_valid() != valid;
    });
  for (auto& t : readers) t.join();
  stop = true;
  compactor.join();
  EXPECT_EQ(mismatches, 0);
  EXPECT_TRUE(handle.cold());
  EXPECT_EQ(handle.state(), VolumeHandle::State::Compact);
}

}  // namespace
}  // namespace fdslam::map
