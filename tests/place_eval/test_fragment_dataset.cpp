#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/place_eval/fragment_dataset.hpp"
#include "fdslam/io/ply.hpp"
#include "fdslam/sim/sequence.hpp"
#include "test_data.hpp"

namespace fdslam::eval {
namespace {

/// 30 frames of the synthetic loop's start at 160x120, without noise.
std::string synthetic_sequence(const fdslam::testing::TempDir& tmp) {
  sim::SynthConfig c;
  c.frames = 300;
  c.first_frames = 30;
  c.width = 160;
  c.height = 120;
  c.noise = false;
  sim::write_sequence(tmp / "seq", c);
  return tmp / "seq";
}

FragmentSettings settings(std::size_t frames) {
  FragmentSettings s;
  s.fragments.frames_per_fragment = frames;
  s.fragments.cloud.max_points = 1000;
  return s;
}

TEST(FragmentDataset, FusesFragmentsWithTheirPosesCloudsAndOverlaps) {
  fdslam::testing::TempDir tmp;
  const auto dataset = io::open_dataset(synthetic_sequence(tmp));
  FragmentDataset data;
  add_fragments(*dataset, "seq", tmp / "out", settings(10), data);
  ASSERT_EQ(data.fragments.size(), 3u);
  EXPECT_TRUE(data.skipped.empty());
  for (std::size_t k = 0; k < 3; ++k) {
    const Fragment& f = data.fragments[k];
    EXPECT_EQ(f.first_frame, 10 * k);
    EXPECT_EQ(f.last_frame, 10 * k + 9);
    EXPECT_EQ(f.middle_frame, 10 * k + 5);
    EXPECT_TRUE(f.T_world_fragment.isApprox(*dataset->ground_truth(f.first_frame)));
    const TriangleMesh cloud = io::read_ply((std::filesystem::path(tmp / "out") / f.cloud_file).string());
    EXPECT_EQ(cloud.vertices.size(), f.points);
    EXPECT_LE(f.points, 1000u);
    EXPECT_GT(f.points, 800u);
    EXPECT_EQ(cloud.colours.size(), f.points);
  }
  // Every pair once, in order (0, 1), (0, 2), (1, 2): neighbours share view, both directions alike; the
  // camera turns on, so fragments 0 and 2 share less.
  ASSERT_EQ(data.overlaps.size(), 3u);
  for (const FragmentOverlap& o : data.overlaps) {
    EXPECT_LT(o.a, o.b);
    EXPECT_NEAR(o.a_in_b, o.b_in_a, 0.2);
  }
  EXPECT_GT(data.overlaps[0].a_in_b, 0.4);
  EXPECT_GT(data.overlaps[2].a_in_b, 0.4);
  EXPECT_LT(data.overlaps[1].a_in_b, data.overlaps[0].a_in_b);

  write_index(tmp / "out", settings(10), data);
  std::ifstream in(tmp / "out/index.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "fdslam fragments 1");
  ASSERT_EQ(j["fragments"].size(), 3u);
  EXPECT_EQ(j["fragments"][1]["cloud"], "clouds/seq_1.ply");
  EXPECT_EQ(j["overlaps"].size(), 3u);
}

TEST(FragmentDataset, SmallCloudsAreSkippedWithTheReasonAndPosesAreRequired) {
  fdslam::testing::TempDir tmp;
  const std::string folder = synthetic_sequence(tmp);
  FragmentSettings s = settings(15);
  s.fragments.cloud.min_points = 1000;
  s.fragments.cloud.min_leaf = 1.0;  // a handful of 1 m leaves
  FragmentDataset data;
  add_fragments(*io::open_dataset(folder), "seq", tmp / "out", s, data);
  EXPECT_TRUE(data.fragments.empty());
  ASSERT_EQ(data.skipped.size(), 2u);
  EXPECT_NE(data.skipped[0].find("under 1000"), std::string::npos) << data.skipped[0];

  std::filesystem::remove(std::filesystem::path(folder) / "groundtruth.txt");
  EXPECT_THROW(add_fragments(*io::open_dataset(folder), "seq", tmp / "out", settings(10), data), InputError);
}

}  // namespace
}  // namespace fdslam::eval
