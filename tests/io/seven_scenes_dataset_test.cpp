#include "fdslam/io/seven_scenes_dataset.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/io/image_io.hpp"
#include "io_test_util.hpp"
#include "test_data.hpp"

namespace fdslam::io {
namespace {

using fdslam::testing::make_colour;
using fdslam::testing::TempDir;
using fdslam::testing::write_raw_depth;
using fdslam::testing::write_text;

constexpr int kW = 320;
constexpr int kH = 240;

std::string frame_name(int n, const std::string& suffix) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "frame-%06d.%s", n, suffix.c_str());
  return buffer;
}

/// Row-major 4x4 text of a rotation about z by `angle` (scaled by `scale`, as 7-Scenes files are not quite
/// orthonormal) and translation (n, 2n, 3n) / 10.
std::string pose_text(int n, double angle, double scale = 0.99995) {
  char buffer[512];
  const double c = std::cos(angle) * scale, s = std::sin(angle) * scale;
  std::snprintf(buffer, sizeof(buffer),
                "%.18e %.18e %.18e %.18e\n%.18e %.18e %.18e %.18e\n%.18e %.18e %.18e %.18e\n0 0 0 1\n", c, -s,
                0.0, n / 10.0, s, c, 0.0, 2 * n / 10.0, 0.0, 0.0, scale, 3 * n / 10.0);
  return buffer;
}

/// Frames 0, 1, 2 (PNG colour), depth in mm with 0 and 65535 holes, poses, camera-intrinsics.txt.
class SevenScenesFolder {
 public:
  SevenScenesFolder() {
    for (int n = 0; n < 3; ++n) {
      write_colour(dir_ / frame_name(n, "color.png"), make_colour(kW, kH, n));
      cv::Mat raw(kH, kW, CV_16UC1, cv::Scalar(1500 + 100 * n));
      raw.at<uint16_t>(0, 0) = 0;
      raw.at<uint16_t>(0, 1) = 65535;
      write_raw_depth(dir_ / frame_name(n, "depth.png"), raw);
      write_text(dir_ / frame_name(n, "pose.txt"), pose_text(n, 0.1 * n));
    }
    write_text(dir_ / "camera-intrinsics.txt", "5.8e+02 0 3.2e+02\n0 5.8e+02 2.4e+02\n0 0 1\n");
  }
  std::string path() const { return dir_.path().string(); }
  std::string operator/(const std::string& name) const { return dir_ / name; }

 private:
  TempDir dir_;
};

TEST(SevenScenesDataset, ReadsFramesDepthPosesAndIntrinsics) {
  SevenScenesFolder folder;
  EXPECT_EQ(detect_layout(folder.path()), Layout::SevenScenes);
  const auto ds = open_dataset(folder.path());
  EXPECT_EQ(ds->layout(), Layout::SevenScenes);
  ASSERT_EQ(ds->size(), 3u);
  EXPECT_DOUBLE_EQ(ds->depth_scale(), 1000.0);
  EXPECT_TRUE(ds->has_ground_truth());
  EXPECT_DOUBLE_EQ(ds->camera().fx, 580.0);
  EXPECT_DOUBLE_EQ(ds->camera().cy, 240.0);
  EXPECT_EQ(ds->camera().width, kW);
  for (int n = 0; n < 3; ++n) {
    const auto f = ds->frame(static_cast<std::size_t>(n));
    EXPECT_DOUBLE_EQ(f.timestamp, n / 30.0);
    EXPECT_NEAR(f.depth.at<float>(5, 5), 1.5 + 0.1 * n, 1e-6);
    EXPECT_EQ(f.depth.at<float>(0, 0), 0.0f);
    EXPECT_EQ(f.depth.at<float>(0, 1), 0.0f) << "65535 is invalid";
    EXPECT_EQ(f.colour.at<cv::Vec3b>(2, 3),
              cv::Vec3b(static_cast<uint8_t>(3 + n), 2, static_cast<uint8_t>(10 * n + 1)));
    ASSERT_TRUE(f.T_world_camera);
    const Mat3 R = f.T_world_camera->linear();
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-12) << "orthonormalised";
    EXPECT_NEAR(R(1, 0), std::sin(0.1 * n), 1e-9);
    EXPECT_NEAR(f.T_world_camera->translation().z(), 0.3 * n, 1e-12);
  }
}

TEST(SevenScenesDataset, ColourIsNotRegisteredUnlessTheConfigSaysSo) {
  SevenScenesFolder folder;
  EXPECT_FALSE(open_dataset(folder.path())->colour_registered());
  DatasetConfig config;
  config.colour_registered = true;
  EXPECT_TRUE(open_dataset(folder.path(), config)->colour_registered());
}

TEST(SevenScenesDataset, DefaultIntrinsicsWithoutFile) {
  SevenScenesFolder folder;
  std::filesystem::remove(folder / "camera-intrinsics.txt");
  const auto cam = open_dataset(folder.path())->camera();
  EXPECT_DOUBLE_EQ(cam.fx, 585.0);
  EXPECT_DOUBLE_EQ(cam.fy, 585.0);
  EXPECT_DOUBLE_EQ(cam.cx, 320.0);
  EXPECT_DOUBLE_EQ(cam.cy, 240.0);
}

TEST(SevenScenesDataset, DetectionWinsOverDerivedTumFiles) {
  SevenScenesFolder folder;
  write_text(folder / "associations_tum.txt",
             "0.000000 frame-000000.color.png 0.000000 frame-000000.depth.png\n");
  write_text(folder / "groundtruth_tum.txt", "0.0 0 0 0 0 0 0 1\n");
  write_text(folder / "rgb.txt", "0.0 frame-000000.color.png\n");
  EXPECT_EQ(detect_layout(folder.path()), Layout::SevenScenes);
  const auto ds = open_dataset(folder.path());
  EXPECT_EQ(ds->size(), 3u);
  // It says that TUM's rgb.txt is ignored; without rgb.txt / depth.txt (only the *_tum copies) it says
  // nothing.
  ASSERT_EQ(ds->warnings().size(), 1u);
  EXPECT_NE(ds->warnings()[0].find("its TUM lists (rgb.txt, depth.txt) and any groundtruth.txt are ignored"),
            std::string::npos)
      << ds->warnings()[0];
  std::filesystem::remove(folder / "rgb.txt");
  EXPECT_TRUE(open_dataset(folder.path())->warnings().empty());
}

TEST(SevenScenesDataset, JpegColourAndNoPoses) {
  TempDir dir;
  write_colour(dir / frame_name(4, "color.jpg"), make_colour(kW, kH, 0));
  write_raw_depth(dir / frame_name(4, "depth.png"), cv::Mat(kH, kW, CV_16UC1, cv::Scalar(0)));
  const auto ds = open_dataset(dir.path().string());
  ASSERT_EQ(ds->size(), 1u);
  EXPECT_FALSE(ds->has_ground_truth());
  const auto f = ds->frame(0);
  EXPECT_DOUBLE_EQ(f.timestamp, 4 / 30.0);
  EXPECT_EQ(count_valid_depth(f.depth), 0u) << "a blank depth frame is legal";
}

TEST(SevenScenesDataset, NanPoseNamesFile) {
  SevenScenesFolder folder;
  write_text(folder / frame_name(1, "pose.txt"), "1 0 0 0\n0 1 0 nan\n0 0 1 0\n0 0 0 1\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()),
                     frame_name(1, "pose.txt") + ": pose matrix has a non-finite");
}

TEST(SevenScenesDataset, WrongNumberCountNamesFile) {
  SevenScenesFolder folder;
  write_text(folder / frame_name(2, "pose.txt"), "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), frame_name(2, "pose.txt") + ": expected a 4x4 matrix");
  write_text(folder / frame_name(2, "pose.txt"), "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1 1\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), frame_name(2, "pose.txt") + ": expected a 4x4 matrix");
}

TEST(SevenScenesDataset, NonNumberNamesFileAndLine) {
  SevenScenesFolder folder;
  write_text(folder / frame_name(0, "pose.txt"), "1 0 0 0\n0 1 0 0\n0 0 one 0\n0 0 0 1\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), frame_name(0, "pose.txt") + ":3");
}

TEST(SevenScenesDataset, NonOrthonormalRotationNamesFile) {
  SevenScenesFolder folder;
  write_text(folder / frame_name(1, "pose.txt"), pose_text(1, 0.3, 1.1));
  EXPECT_INPUT_ERROR(open_dataset(folder.path()),
                     frame_name(1, "pose.txt") + ": rotation block is not orthonormal");
  write_text(folder / frame_name(1, "pose.txt"), "1 0 0 0\n0 1 0 0\n0 0 -1 0\n0 0 0 1\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "reflection");
  write_text(folder / frame_name(1, "pose.txt"), "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "last row");
}

TEST(SevenScenesDataset, MissingFilesAreNamed) {
  SevenScenesFolder folder;
  std::filesystem::remove(folder / frame_name(1, "pose.txt"));
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), frame_name(1, "pose.txt"));
  SevenScenesFolder other;
  std::filesystem::remove(other / frame_name(2, "depth.png"));
  EXPECT_INPUT_ERROR(open_dataset(other.path()), frame_name(2, "depth.png"));
}

TEST(SevenScenesDataset, CorruptImagesAreNamed) {
  SevenScenesFolder folder;
  write_text(folder / frame_name(1, "color.png"), "garbage");
  write_text(folder / frame_name(2, "depth.png"), "garbage");
  const auto ds = open_dataset(folder.path());
  EXPECT_INPUT_ERROR(ds->frame(1), frame_name(1, "color.png"));
  EXPECT_INPUT_ERROR(ds->frame(2), frame_name(2, "depth.png"));
}

TEST(SevenScenesDataset, ColourDepthSizeMismatchIsNamed) {
  SevenScenesFolder folder;
  write_colour(folder / frame_name(1, "color.png"), make_colour(kW / 2, kH / 2, 1));
  EXPECT_INPUT_ERROR(open_dataset(folder.path())->frame(1),
                     frame_name(1, "color.png") + ": colour image is 160x120");
}

TEST(SevenScenesDataset, BadIntrinsicsFileIsNamed) {
  SevenScenesFolder folder;
  write_text(folder / "camera-intrinsics.txt", "585 0 320\n0 585 240\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "camera-intrinsics.txt: expected a 3x3 matrix");
  write_text(folder / "camera-intrinsics.txt", "585 1 320\n0 585 240\n0 0 1\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "camera-intrinsics.txt: intrinsic matrix must be");
}

TEST(SevenScenesDataset, PoseParserAcceptsTabsAndComments) {
  const Pose T = parse_seven_scenes_pose("# pose\n1\t0\t0\t0.5\n0 1 0 0\n0 0 1 0\n0 0 0 1\n", "p.txt");
  EXPECT_DOUBLE_EQ(T.translation().x(), 0.5);
  EXPECT_TRUE(T.linear().isIdentity(1e-15));
}

}  // namespace
}  // namespace fdslam::io
