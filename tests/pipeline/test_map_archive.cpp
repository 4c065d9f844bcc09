// Saved maps (issue 19): a map saved and loaded comes back whole (poses, frame ranges, flags, volumes bit
// for bit, keyframes), and a folder that is not exactly a saved map of this version is refused, naming the
// file.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "fdslam/core/error.hpp"
#include "fdslam/pipeline/map_archive.hpp"
#include "synthetic_sequence.hpp"
#include "test_data.hpp"

namespace fdslam::pipeline {
namespace {

/// Two sub-maps of the synthetic loop (frames 0-9 and 10-19, 2 cm voxels), the second one unanchored.
std::vector<Submap> two_submaps(const SyntheticSequence& seq) {
  std::vector<Submap> submaps;
  for (int id = 0; id < 2; ++id) {
    Submap s;
    s.id = id;
    s.first_frame = 10 * std::size_t(id);
    s.last_frame = s.first_frame + 9;
    s.T_world_submap = seq.poses[s.first_frame];
    s.anchored = id == 0;
    s.started_lost = id == 1;
    map::TsdfConfig tsdf;
    tsdf.voxel_size = 0.02;
    tsdf.truncation = 0.06;
    s.volume = std::make_shared<map::VolumeHandle>(map::TsdfVolume(tsdf));
    for (std::size_t i = s.first_frame; i <= s.last_frame; ++i) {
      const RgbdFrame f = seq.frame(i);
      if (i == s.first_frame)
        s.keyframe = {i, f.timestamp, std::make_shared<KeyframeImages>(f.colour, f.depth)};
      s.volume->writable().integrate(f, seq.camera(), s.T_world_submap.inverse() * seq.poses[i]);
    }
    submaps.push_back(std::move(s));
  }
  return submaps;
}

bool same_voxels(const map::TsdfVolume& a, const map::TsdfVolume& b) {
  if (a.num_blocks() != b.num_blocks()) return false;
  for (std::size_t i = 0; i < a.num_blocks(); ++i) {
    const auto k = static_cast<std::int32_t>(i);
    if (a.pool().coord(k) != b.pool().coord(k) ||
        std::memcmp(a.pool().block(k).voxels, b.pool().block(k).voxels, sizeof(map::VoxelBlock)) != 0)
      return false;
  }
  return true;
}

TEST(MapArchive, ASavedMapComesBackWhole) {
  const SyntheticSequence seq(/*noise=*/true);
  const std::vector<Submap> submaps = two_submaps(seq);
  fdslam::testing::TempDir tmp;
  const std::string folder = tmp / "map";
  save_map(submaps, seq.camera(), folder);
  const MapArchive back = load_map(folder);
  EXPECT_EQ(back.camera.fx, seq.camera().fx);
  EXPECT_EQ(back.camera.width, seq.camera().width);
  ASSERT_EQ(back.submaps.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE("sub-map " + std::to_string(i));
    const Submap &a = submaps[i], &b = back.submaps[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_TRUE(a.T_world_submap.matrix() == b.T_world_submap.matrix()) << "poses round-trip exactly";
    EXPECT_EQ(a.first_frame, b.first_frame);
    EXPECT_EQ(a.last_frame, b.last_frame);
    EXPECT_EQ(a.anchored, b.anchored);
    EXPECT_EQ(a.started_lost, b.started_lost);
    EXPECT_EQ(a.keyframe.frame_index, b.keyframe.frame_index);
    EXPECT_EQ(a.keyframe.timestamp, b.keyframe.timestamp);
    EXPECT_TRUE(same_voxels(*a.volume->pin(), *b.volume->pin()));
    const KeyframeImages::Images ka = a.keyframe.images->get(), kb = b.keyframe.images->get();
    EXPECT_EQ(cv::norm(ka.colour, kb.colour, cv::NORM_INF), 0.0);
    ASSERT_EQ(kb.depth.type(), CV_32FC1);
    EXPECT_LE(cv::norm(ka.depth, kb.depth, cv::NORM_INF), 1.01e-4) << "0.1 mm rounding";
  }
  // A second save into the same folder replaces the first.
  save_map({}, seq.camera(), folder);
  EXPECT_TRUE(load_map(folder).submaps.empty());
}

/// The InputError message of loading `folder`, or "" when it loads.
std::string load_error(const std::string& folder) {
  try {
    load_map(folder);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void replace_in_file(const std::string& path, const std::string& from, const std::string& to) {
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  std::ofstream(path, std::ios::trunc) << text;
}

TEST(MapArchive, AFolderThatIsNotExactlyASavedMapIsRefused) {
  const SyntheticSequence seq(/*noise=*/false);
  const std::vector<Submap> submaps = two_submaps(seq);
  fdslam::testing::TempDir tmp;
  const auto fresh = [&](const std::string& name) {
    const std::string folder = tmp / name;
    save_map(submaps, seq.camera(), folder);
    return folder;
  };
  const auto has = [](const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
  };

  std::filesystem::create_directories(tmp / "empty");
  EXPECT_TRUE(
      has(load_error(tmp / "empty"), "no manifest.json (not a saved map, or a save that did not finish)"));

  const std::string newer = fresh("newer");
  replace_in_file(newer + "/manifest.json", "\"format_version\": 1", "\"format_version\": 2");
  EXPECT_TRUE(has(load_error(newer), "map format version 2; this build reads version 1 only"))
      << load_error(newer);

  const std::string malformed = fresh("malformed");
  replace_in_file(malformed + "/manifest.json", "\"submaps\"", "\"submaps\" oops");
  EXPECT_TRUE(has(load_error(malformed), "manifest.json: malformed")) << load_error(malformed);

  const std::string truncated = fresh("truncated");
  std::filesystem::resize_file(truncated + "/submap_1.tsdf",
                               std::filesystem::file_size(truncated + "/submap_1.tsdf") - 10);
  EXPECT_TRUE(has(load_error(truncated), "submap_1.tsdf: ")) << load_error(truncated);
  EXPECT_TRUE(has(load_error(truncated), "(truncated or replaced)")) << load_error(truncated);

  const std::string corrupted = fresh("corrupted");
  {
    std::fstream f(corrupted + "/keyframe_0.png", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x55');
  }
  EXPECT_TRUE(has(load_error(corrupted), "keyframe_0.png: its checksum differs from the manifest's"))
      << load_error(corrupted);

  const std::string missing = fresh("missing");
  std::filesystem::remove(missing + "/keyframe_1.depth.png");
  EXPECT_TRUE(has(load_error(missing), "keyframe_1.depth.png: file not found")) << load_error(missing);
}

}  // namespace
}  // namespace fdslam::pipeline
