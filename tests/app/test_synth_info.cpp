#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_test_util.hpp"
#include "fdslam/app/command.hpp"
#include "fdslam/eval/trajectory_error.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/io/ply.hpp"
#include "test_data.hpp"

namespace fdslam::app {
namespace {

using testing::cli;

// A random room: its own SOURCE.txt, and the same camera loop whatever the paint (the layout is the seed's).
TEST(SynthCommand, RandomRoomsKeepTheirLayoutAcrossTexturings) {
  fdslam::testing::TempDir tmp;
  std::string out, err;
  for (const char* t : {"textured", "textureless"})
    ASSERT_EQ(cli({"synth", tmp / t, "--scene", "random", "--texturing", t, "--seed", "4", "--frames", "30",
                   "--first", "6", "--width", "160", "--height", "120"},
                  &out, &err),
              0)
        << err;
  EXPECT_NE(out.find("random scene (textureless), seed 4"), std::string::npos) << out;
  const auto a = io::read_tum_trajectory(tmp / "textured/groundtruth.txt");
  const auto b = io::read_tum_trajectory(tmp / "textureless/groundtruth.txt");
  ASSERT_EQ(a.size(), 6u);
  ASSERT_EQ(b.size(), 6u);
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(a[i].T_world_camera.matrix(), b[i].T_world_camera.matrix());
  const auto dataset = io::open_dataset(tmp / "textureless");
  EXPECT_GT(count_valid_depth(dataset->frame(0).depth), dataset->frame(0).depth.total() * 9 / 10);
  std::ifstream source(tmp / "textureless/SOURCE.txt");
  const std::string text((std::istreambuf_iterator<char>(source)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("a random room drawn from the seed"), std::string::npos);
  EXPECT_NE(text.find("surfaces textureless"), std::string::npos);
  EXPECT_EQ(cli({"synth", tmp / "x", "--scene", "random", "--texturing", "shiny"}, &out, &err), 2);
}

// The synthetic sequence is read back by the TUM reader with its exact ground truth and intrinsics.
TEST(SynthCommand, WritesASequenceTheTumReaderServes) {
  fdslam::testing::TempDir tmp;
  const std::string dir = tmp / "seq";
  std::string out, err;
  ASSERT_EQ(cli({"synth", dir, "--frames", "12", "--width", "160", "--height", "120", "--noise", "off"}, &out,
                &err),
            0)
      << err;
  const auto dataset = io::open_dataset(dir);
  EXPECT_EQ(dataset->layout(), io::Layout::Tum);
  ASSERT_EQ(dataset->size(), 12u);
  EXPECT_EQ(dataset->camera().width, 160);
  EXPECT_DOUBLE_EQ(dataset->camera().fx, 525.0 * 160 / 640);
  ASSERT_TRUE(dataset->has_ground_truth());
  const auto gt = io::read_tum_trajectory(dir + "/groundtruth.txt");
  ASSERT_EQ(gt.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    const RgbdFrame f = dataset->frame(i);
    ASSERT_TRUE(f.T_world_camera.has_value());
    EXPECT_LT((f.T_world_camera->matrix() - gt[i].T_world_camera.matrix()).norm(), 1e-6);
    EXPECT_GT(count_valid_depth(f.depth), f.depth.total() * 9 / 10);
  }
  EXPECT_FALSE(io::read_ply(dir + "/scene_mesh.ply").triangles.empty());

  ASSERT_EQ(cli({"info", dir, "--json"}, &out, &err), 0) << err;
  const auto info = nlohmann::json::parse(out);
  EXPECT_EQ(info["layout"], "tum");
  EXPECT_EQ(info["frames"], 12);
  EXPECT_EQ(info["ground_truth"], true);
  EXPECT_GT(info["depth"]["min_m"].get<double>(), 0.3);
  EXPECT_LT(info["depth"]["max_m"].get<double>(), 8.0);

  // The ground truth evaluated against itself: zero error, every pose matched.
  ASSERT_EQ(cli({"eval", "ate", dir + "/groundtruth.txt", dir + "/groundtruth.txt", "--json"}, &out, &err),
            0);
  const auto ate = nlohmann::json::parse(out);
  EXPECT_EQ(ate["pairs"], 12);
  EXPECT_LT(ate["rmse"].get<double>(), 1e-9);
}

TEST(SynthCommand, BadArgumentsAreRejected) {
  fdslam::testing::TempDir tmp;
  EXPECT_EQ(cli({"synth", tmp / "x", "--frames", "0"}), 2);
  EXPECT_EQ(cli({"synth", tmp / "x", "--noise", "maybe"}), 2);
  std::string err;
  // A regular file where the output folder should be.
  { std::ofstream(tmp / "file") << "x"; }
  EXPECT_EQ(cli({"synth", tmp / "file", "--frames", "2", "--width", "32", "--height", "24"}, nullptr, &err),
            2);
  EXPECT_NE(err.find("file"), std::string::npos) << err;
}

TEST(InfoCommand, UnknownLayoutAndMissingFolderNameTheFolder) {
  fdslam::testing::TempDir tmp;
  std::string err;
  EXPECT_EQ(cli({"info", tmp.path().string()}, nullptr, &err), 2);
  EXPECT_NE(err.find("no known RGB-D data-set layout"), std::string::npos) << err;
  EXPECT_EQ(cli({"info", tmp / "absent"}, nullptr, &err), 2);
  EXPECT_NE(err.find("absent"), std::string::npos) << err;
  EXPECT_EQ(cli({"info", tmp.path().string(), "--layout", "kinect"}, nullptr, &err), 2);
  EXPECT_NE(err.find("kinect"), std::string::npos) << err;
}

// Random room 36 (docs/records/tracker.md's cross-validation) sees far walls: more than a quarter of its depth lies
// beyond the TSDF's 4 m, which info says; with the range raised to 8 m it says nothing.
TEST(InfoCommand, WarnsWhenMuchOfTheDepthLiesBeyondTheMap) {
  fdslam::testing::TempDir tmp;
  std::string out, err;
  ASSERT_EQ(cli({"synth", tmp / "room", "--scene", "random", "--seed", "36", "--texturing", "mixed",
                 "--frames", "400", "--first", "8", "--width", "160", "--height", "120"},
                &out, &err),
            0)
      << err;
  ASSERT_EQ(cli({"info", tmp / "room"}, &out, &err), 0) << err;
  EXPECT_NE(out.find("lies beyond pipeline.tsdf.max_depth = 4.0 m"), std::string::npos) << out;
  ASSERT_EQ(cli({"info", tmp / "room", "--json"}, &out, &err), 0) << err;
  EXPECT_GT(nlohmann::json::parse(out)["depth"]["beyond_map_fraction"].get<double>(), 0.25);
  std::ofstream(tmp / "far.yaml") << "pipeline:\n  tsdf:\n    max_depth: 8.0\n";
  ASSERT_EQ(cli({"-c", tmp / "far.yaml", "info", tmp / "room"}, &out, &err), 0) << err;
  EXPECT_EQ(out.find("lies beyond"), std::string::npos) << out;
}

TEST(InfoCommand, RealRedKitchen) {
  FDSLAM_REQUIRE_DATA(dir, "7scenes_redkitchen");
  std::string out, err;
  ASSERT_EQ(cli({"info", dir.string(), "--json", "--stride", "100"}, &out, &err), 0) << err;
  const auto info = nlohmann::json::parse(out);
  EXPECT_EQ(info["layout"], "7scenes");
  EXPECT_EQ(info["frames"], 1000);
  EXPECT_DOUBLE_EQ(info["intrinsics"]["fx"].get<double>(), 585.0);
  EXPECT_NEAR(info["depth"]["min_m"].get<double>(), 0.801, 0.01);  // SOURCE.txt: valid range 801..3975 mm
  EXPECT_LT(info["depth"]["max_m"].get<double>(), 3.976);
}

}  // namespace
}  // namespace fdslam::app
