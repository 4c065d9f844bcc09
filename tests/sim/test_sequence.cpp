#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/io/image_io.hpp"
#include "fdslam/io/ply.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/sim/render.hpp"
#include "fdslam/sim/sequence.hpp"
#include "fdslam/sim/trajectory.hpp"
#include "input_error.hpp"
#include "test_data.hpp"

namespace fdslam::sim {
namespace {

namespace fs = std::filesystem;
using fdslam::testing::TempDir;

SynthConfig small_config() {
  SynthConfig c;
  c.frames = 10;
  c.width = 160;
  c.height = 120;
  return c;
}

std::vector<std::string> data_lines(const std::string& path) {
  std::istringstream in(io::read_text_file(path));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!io::is_comment_or_blank(line)) lines.push_back(line);
  return lines;
}

TEST(Sequence, ConfigCamera) {
  SynthConfig c;
  const PinholeCamera full = c.camera();
  EXPECT_EQ(full.width, 640);
  EXPECT_EQ(full.fx, 525.0);
  EXPECT_EQ(full.fy, 525.0);
  EXPECT_EQ(full.cx, 319.5);
  EXPECT_EQ(full.cy, 239.5);
  c.width = 160;
  c.height = 120;
  EXPECT_EQ(c.camera().fx, 131.25);
  EXPECT_EQ(c.camera().cx, 79.5);
  PinholeCamera k;
  k.fx = 500;
  k.fy = 501;
  k.cx = 80;
  k.cy = 61;
  c.intrinsics = k;
  EXPECT_EQ(c.camera().fy, 501.0);
  EXPECT_EQ(c.camera().width, 160);
  EXPECT_EQ(frame_timestamp(c, 0), "1.000000");
  EXPECT_EQ(frame_timestamp(c, 1), "1.033333");
  EXPECT_EQ(frame_timestamp(c, 30), "2.000000");
}

TEST(Sequence, WritesAReadableTumFolder) {
  TempDir dir;
  const std::string out = dir / "seq";
  const SynthConfig config = small_config();
  std::vector<std::pair<std::size_t, std::size_t>> calls;
  write_sequence(out, config, [&](std::size_t done, std::size_t total) { calls.emplace_back(done, total); });
  ASSERT_FALSE(calls.empty());
  EXPECT_EQ(calls.back(), std::make_pair(std::size_t{10}, std::size_t{10}));
  for (std::size_t i = 1; i < calls.size(); ++i) EXPECT_GE(calls[i].first, calls[i - 1].first);

  for (const char* name : {"rgb.txt", "depth.txt", "associations.txt", "groundtruth.txt", "camera.txt",
                           "scene_mesh.ply", "SOURCE.txt"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / name)) << name;
  EXPECT_EQ(io::read_text_file(out + "/rgb.txt").rfind("# color images\n", 0), 0u);
  EXPECT_EQ(io::read_text_file(out + "/depth.txt").rfind("# depth maps\n", 0), 0u);

  const auto rgb = data_lines(out + "/rgb.txt"), depth = data_lines(out + "/depth.txt");
  const auto assoc = data_lines(out + "/associations.txt");
  ASSERT_EQ(rgb.size(), 10u);
  ASSERT_EQ(depth.size(), 10u);
  ASSERT_EQ(assoc.size(), 10u);
  EXPECT_EQ(rgb[3], "1.100000 rgb/1.100000.png");
  EXPECT_EQ(depth[3], "1.100000 depth/1.100000.png");
  EXPECT_EQ(assoc[3], "1.100000 rgb/1.100000.png 1.100000 depth/1.100000.png");

  const auto gt = io::read_tum_trajectory(out + "/groundtruth.txt");
  ASSERT_EQ(gt.size(), 10u);
  const auto poses = trajectory(config);
  for (std::size_t i = 0; i < gt.size(); ++i) {
    EXPECT_DOUBLE_EQ(gt[i].timestamp, std::stod(frame_timestamp(config, i)));
    EXPECT_LT((gt[i].T_world_camera.matrix() - poses[i].matrix()).cwiseAbs().maxCoeff(), 1e-8);
  }

  const auto camera_lines = data_lines(out + "/camera.txt");
  ASSERT_EQ(camera_lines.size(), 1u);
  const auto cam = io::split_fields(camera_lines[0]);
  ASSERT_EQ(cam.size(), 4u);
  EXPECT_EQ(cam[0], "131.25");
  EXPECT_EQ(cam[2], "79.5");

  // Images read back; depth matches the renderer within the 16-bit quantisation (0.1 mm).
  const cv::Mat colour = cv::imread(out + "/rgb/1.100000.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(colour.type(), CV_8UC3);
  EXPECT_EQ(colour.size(), cv::Size(160, 120));
  const cv::Mat raw = cv::imread(out + "/depth/1.100000.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  const RgbdFrame f = render_frame(make_default_scene(config.seed), config.camera(), poses[3], true,
                                   frame_seed(config.seed, 3), config.noise_model);
  const cv::Mat read = io::read_depth(out + "/depth/1.100000.png", 5000.0);
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 160; ++u) ASSERT_NEAR(read.at<float>(v, u), f.depth.at<float>(v, u), 1.01e-4);
  const cv::Mat rgb_read = io::read_colour(out + "/rgb/1.100000.png");
  EXPECT_EQ(cv::norm(rgb_read, f.colour, cv::NORM_INF), 0.0);

  const TriangleMesh mesh = io::read_ply(out + "/scene_mesh.ply");
  EXPECT_GT(mesh.triangles.size(), 10000u);
  const std::string source = io::read_text_file(out + "/SOURCE.txt");
  EXPECT_NE(source.find("Seed: 1"), std::string::npos);
  EXPECT_NE(source.find("Frames: 10"), std::string::npos);
  EXPECT_NE(source.find("Handa"), std::string::npos);
}

TEST(Sequence, Deterministic) {
  TempDir dir;
  SynthConfig config = small_config();
  config.frames = 3;
  write_sequence(dir / "a", config);
  write_sequence(dir / "b", config);
  for (const char* f : {"rgb/1.066667.png", "depth/1.066667.png", "groundtruth.txt", "scene_mesh.ply"})
    EXPECT_EQ(io::read_text_file(dir / ("a/" + std::string(f))),
              io::read_text_file(dir / ("b/" + std::string(f))))
        << f;
}

TEST(Sequence, BlackedOutFramesHaveNoDepthOrColourButKeepTheirGroundTruth) {
  TempDir dir;
  SynthConfig config = small_config();
  config.frames = 4;
  config.blackout_begin = 1;
  config.blackout_end = 3;
  write_sequence(dir / "seq", config);
  for (std::size_t i = 0; i < 4; ++i) {
    const std::string ts = frame_timestamp(config, i);
    const cv::Mat depth = cv::imread(dir / ("seq/depth/" + ts + ".png"), cv::IMREAD_UNCHANGED);
    const cv::Mat colour = cv::imread(dir / ("seq/rgb/" + ts + ".png"), cv::IMREAD_UNCHANGED);
    const bool dark = i == 1 || i == 2;
    EXPECT_EQ(cv::countNonZero(depth) == 0, dark) << i;
    EXPECT_EQ(cv::countNonZero(colour.reshape(1)) == 0, dark) << i;
  }
  EXPECT_EQ(data_lines(dir / "seq/groundtruth.txt").size(), 4u);
  config.blackout_end = 5;
  EXPECT_THROW(config.validate(), InputError);
}

TEST(Sequence, RejectsBadInput) {
  TempDir dir;
  SynthConfig config = small_config();
  config.frames = 0;
  EXPECT_THROW(write_sequence(dir / "x", config), InputError);
  config = small_config();
  config.width = 0;
  EXPECT_THROW(write_sequence(dir / "x", config), InputError);
  config = small_config();
  config.fps = 0.0;
  EXPECT_THROW(write_sequence(dir / "x", config), InputError);
  std::ofstream(dir / "file") << "not a folder";
  try {
    write_sequence(dir / "file/seq", small_config());
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("file/seq"), std::string::npos) << e.what();
  }
}

// The scene's own section is checked when the scene is drawn from it, and only then.
TEST(Sequence, ChecksTheSceneSectionItUses) {
  SynthConfig config;
  config.random.wall_band = 0.1;
  config.building.door_width = 0.5;
  EXPECT_NO_THROW(config.validate());
  config.scene = SceneKind::Random;
  EXPECT_INPUT_ERROR(config.validate(), "synth.random: wall_band must be > 0.2 (got 0.1)");
  config.scene = SceneKind::Building;
  EXPECT_INPUT_ERROR(config.validate(), "synth.building: door_width must be at least 1 (got 0.5)");
  config.building = {};
  config.blackout_begin = 4;
  EXPECT_INPUT_ERROR(config.validate(), "synth: blackout_end and blackout_begin must make a range [4, 0)");
}

}  // namespace
}  // namespace fdslam::sim
