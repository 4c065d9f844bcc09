#include "fdslam/io/tum_dataset.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/io/camera_presets.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/io/image_io.hpp"
#include "fdslam/io/text_parse.hpp"
#include "io_test_util.hpp"
#include "test_data.hpp"

namespace fdslam::io {
namespace {

using fdslam::testing::make_colour;
using fdslam::testing::make_depth;
using fdslam::testing::TempDir;
using fdslam::testing::write_text;

constexpr int kW = 320;
constexpr int kH = 240;

/// A synthetic TUM folder: 3 colour frames at 1.0, 1.1, 1.2 s; depth 2 ms later; ground truth covering the
/// first two frames only.
class TumFolder {
 public:
  /// `name`: a sub-folder of the temporary folder to write the sequence to (the name a camera preset is
  /// picked from); empty: the temporary folder itself.
  explicit TumFolder(const std::string& name = "", int width = kW, int height = kH)
      : root_(dir_.path() / name) {
    std::filesystem::create_directories(root_ / "rgb");
    std::filesystem::create_directories(root_ / "depth");
    std::string rgb = "# color images\n# file: 'synthetic'\n# timestamp filename\n";
    std::string depth = "# depth maps\n# file: 'synthetic'\n# timestamp filename\n";
    for (int k = 0; k < 3; ++k) {
      const std::string t_rgb = std::to_string(1.0 + 0.1 * k), t_depth = std::to_string(1.002 + 0.1 * k);
      write_colour(*this / ("rgb/" + t_rgb + ".png"), make_colour(width, height, k));
      write_depth(*this / ("depth/" + t_depth + ".png"), make_depth(width, height, 1.0f + 0.5f * k), 5000.0);
      rgb += t_rgb + " rgb/" + t_rgb + ".png\n";
      depth += t_depth + " depth/" + t_depth + ".png\n";
    }
    write_text(*this / "rgb.txt", rgb);
    write_text(*this / "depth.txt", depth);
    write_text(*this / "groundtruth.txt",
               "# timestamp tx ty tz qx qy qz qw\n"
               "0.995 1 2 3 0 0 0 1\n"
               "1.005 1.5 2 3 0 0 0.7071067811865476 0.7071067811865476\n"
               "1.099 4 5 6 0 0 0 1\n");
  }
  std::string path() const { return root_.string(); }
  std::string operator/(const std::string& name) const { return (root_ / name).string(); }

 private:
  TempDir dir_;
  std::filesystem::path root_;
};

TEST(TumDataset, ReadsFramesDepthPosesAndIntrinsics) {
  TumFolder folder;
  EXPECT_EQ(detect_layout(folder.path()), Layout::Tum);
  const auto ds = open_dataset(folder.path());
  ASSERT_EQ(ds->size(), 3u);
  EXPECT_EQ(ds->layout(), Layout::Tum);
  EXPECT_EQ(ds->root(), folder.path());
  EXPECT_DOUBLE_EQ(ds->depth_scale(), 5000.0);
  EXPECT_TRUE(ds->colour_registered());
  EXPECT_TRUE(ds->has_ground_truth());
  const PinholeCamera cam = ds->camera();
  EXPECT_EQ(cam.width, kW);
  EXPECT_EQ(cam.height, kH);
  EXPECT_DOUBLE_EQ(cam.fx, 525.0);
  EXPECT_DOUBLE_EQ(cam.fy, 525.0);
  EXPECT_DOUBLE_EQ(cam.cx, 319.5);
  EXPECT_DOUBLE_EQ(cam.cy, 239.5);
  for (std::size_t i = 0; i < 3; ++i) {
    const RgbdFrame f = ds->frame(i);
    EXPECT_EQ(f.index, i);
    EXPECT_NEAR(f.timestamp, 1.0 + 0.1 * static_cast<double>(i), 1e-9);
    ASSERT_EQ(f.colour.type(), CV_8UC3);
    ASSERT_EQ(f.depth.type(), CV_32FC1);
    EXPECT_EQ(f.colour.at<cv::Vec3b>(5, 7),
              cv::Vec3b(static_cast<uint8_t>(7 + i), 5, static_cast<uint8_t>(10 * i + 1)));
    EXPECT_NEAR(f.depth.at<float>(3, 4), 1.0 + 0.5 * static_cast<double>(i), 1e-6);
    EXPECT_EQ(f.depth.at<float>(3, 0), 0.0f);
    EXPECT_EQ(count_valid_depth(f.depth), static_cast<std::size_t>(kW - 1) * kH);
    EXPECT_EQ(ds->timestamp(i), f.timestamp);
    EXPECT_EQ(ds->ground_truth(i).has_value(), f.T_world_camera.has_value());
  }
  // Frame 2 (1.2 s) has no pose within 0.02 s; frame 1 (1.1 s) takes the pose at 1.099 s.
  const auto f0 = ds->frame(0), f1 = ds->frame(1), f2 = ds->frame(2);
  ASSERT_TRUE(f0.T_world_camera && f1.T_world_camera);
  EXPECT_FALSE(f2.T_world_camera.has_value()) << "no ground truth within 0.02 s of 1.2 s";
  EXPECT_NEAR(f1.T_world_camera->translation().x(), 4.0, 1e-12);
}

TEST(TumDataset, GroundTruthAssociationFollowsAssociatePy) {
  TumFolder folder;
  // 1.0 s: |1.0-0.995| and |1.0-1.005| are nearly equal; in doubles 1.0 - 0.995 = 0.0050000000000000044 and
  // 1.005 - 1.0 = 0.004999999999999893, so the pose at 1.005 s (rotated 90 deg about z) wins.
  const auto f0 = open_dataset(folder.path())->frame(0);
  ASSERT_TRUE(f0.T_world_camera);
  EXPECT_NEAR(f0.T_world_camera->translation().x(), 1.5, 1e-12);
  EXPECT_NEAR(f0.T_world_camera->linear()(1, 0), 1.0, 1e-12);
}

TEST(TumDataset, AssociatesColourAndDepthWithinWindow) {
  TumFolder folder;
  // Depth 0.021 s after colour is outside the 0.02 s window: no pair at all.
  write_text(folder / "depth.txt",
             "1.021 depth/1.002000.png\n1.121 depth/1.102000.png\n1.221 depth/1.202000.png\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "no colour/depth pair");
  DatasetConfig wide;
  wide.max_time_difference = 0.03;
  EXPECT_EQ(open_dataset(folder.path(), wide)->size(), 3u);
}

TEST(TumDataset, UsesAssociationsFileWhenPresent) {
  TumFolder folder;
  write_text(folder / "associations.txt", "1.100000 rgb/1.100000.png 1.102000 depth/1.102000.png\n");
  const auto ds = open_dataset(folder.path());
  ASSERT_EQ(ds->size(), 1u);
  EXPECT_NEAR(ds->frame(0).timestamp, 1.1, 1e-12);
  EXPECT_NEAR(ds->frame(0).depth.at<float>(1, 1), 1.5, 1e-6);
}

TEST(TumDataset, AssociationsFileWithDepthFirstAndAnyName) {
  TumFolder folder;
  std::filesystem::remove(folder / "rgb.txt");
  std::filesystem::remove(folder / "depth.txt");
  write_text(folder / "my_pairs.txt", "1.202000 depth/1.202000.png 1.200000 rgb/1.200000.png\n");
  EXPECT_EQ(detect_layout(folder.path()), Layout::Tum);
  const auto ds = open_dataset(folder.path());
  ASSERT_EQ(ds->size(), 1u);
  const auto f = ds->frame(0);
  EXPECT_NEAR(f.timestamp, 1.2, 1e-12);
  EXPECT_NE(f.depth_path.find("depth/1.202000.png"), std::string::npos);
  EXPECT_NE(f.colour_path.find("rgb/1.200000.png"), std::string::npos);
  EXPECT_NEAR(f.depth.at<float>(1, 1), 2.0, 1e-6);
}

TEST(TumDataset, IntrinsicsFromCameraFileAndOverrides) {
  TumFolder folder;
  write_text(folder / "camera.txt", "# fx fy cx cy\n517.3 516.5 318.6 255.3\n");
  const PinholeCamera from_file = open_dataset(folder.path())->camera();
  EXPECT_DOUBLE_EQ(from_file.fx, 517.3);
  EXPECT_DOUBLE_EQ(from_file.cy, 255.3);
  EXPECT_EQ(from_file.width, kW);
  DatasetConfig config;
  config.intrinsics = PinholeCamera{1, 1, 500.0, 501.0, 160.0, 120.0};
  config.depth_scale = 1000.0;
  const auto ds = open_dataset(folder.path(), config);
  EXPECT_DOUBLE_EQ(ds->camera().fy, 501.0);
  EXPECT_EQ(ds->camera().width, kW) << "image size always comes from the first depth image";
  EXPECT_EQ(ds->camera().height, kH);
  EXPECT_DOUBLE_EQ(ds->depth_scale(), 1000.0);
  EXPECT_NEAR(ds->frame(0).depth.at<float>(1, 1), 5.0, 1e-5) << "raw 5000 / 1000";
}

// A folder named after a TUM camera gets its published calibration, the distortion removed on load; a
// depth correction scales every depth; "none" keeps the layout's default, a camera file wins over the name,
// and an explicit preset wins over the file.
TEST(TumDataset, CameraPresetPickedFromTheFolderName) {
  TumFolder folder("rgbd_dataset_freiburg1_xyz", 640, 480);
  const auto picked = open_dataset(folder.path());
  EXPECT_DOUBLE_EQ(picked->camera().fx, 517.3);
  EXPECT_EQ(picked->camera().width, 640);
  EXPECT_DOUBLE_EQ(picked->distortion().k1, 0.2624);
  EXPECT_DOUBLE_EQ(picked->depth_correction(), 1.0);
  EXPECT_NE(picked->camera_source().find("freiburg1"), std::string::npos) << picked->camera_source();
  // make_depth is a constant depth; the centre pixel keeps it after undistortion, times a correction.
  EXPECT_NEAR(picked->frame(0).depth.at<float>(240, 320), 1.0, 1e-5);
  DatasetConfig scaled;
  scaled.depth_correction = 1.035;
  EXPECT_NEAR(open_dataset(folder.path(), scaled)->frame(0).depth.at<float>(240, 320), 1.035, 1e-5);

  DatasetConfig none;
  none.camera_preset = CameraPreset::None;
  const auto plain = open_dataset(folder.path(), none);
  EXPECT_DOUBLE_EQ(plain->camera().fx, 525.0);
  EXPECT_TRUE(plain->distortion().none());
  EXPECT_DOUBLE_EQ(plain->depth_correction(), 1.0);

  write_text(folder / "camera.txt", "500 501 320 240\n");
  EXPECT_DOUBLE_EQ(open_dataset(folder.path())->camera().fx, 500.0) << "the camera file wins over the name";
  DatasetConfig fr3;
  fr3.camera_preset = CameraPreset::TumFr3;
  EXPECT_DOUBLE_EQ(open_dataset(folder.path(), fr3)->camera().fx, 535.4) << "an explicit preset wins";

  DatasetConfig overrides;
  overrides.distortion = Distortion{};
  overrides.depth_correction = 1.0;
  overrides.camera_preset = CameraPreset::TumFr1;
  const auto plain_fr1 = open_dataset(folder.path(), overrides);
  EXPECT_DOUBLE_EQ(plain_fr1->camera().fx, 517.3);
  EXPECT_TRUE(plain_fr1->distortion().none());
  EXPECT_DOUBLE_EQ(plain_fr1->depth_correction(), 1.0);
}

TEST(TumDataset, PresetForAnotherImageSizeIsAnInputError) {
  TumFolder folder("tum_fr2_small");  // 320x240 images
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "freiburg2");
  DatasetConfig none;
  none.camera_preset = CameraPreset::None;
  EXPECT_EQ(open_dataset(folder.path(), none)->camera().width, kW);
}

TEST(TumDataset, CameraFileWithDistortion) {
  TumFolder folder;
  write_text(folder / "camera.txt", "517.3 516.5 160 120 0.1 -0.2 0.001 0.002 0.05\n");
  const auto ds = open_dataset(folder.path());
  EXPECT_DOUBLE_EQ(ds->distortion().k3, 0.05);
  EXPECT_DOUBLE_EQ(ds->distortion().p2, 0.002);
  write_text(folder / "camera.txt", "517.3 516.5 160 120 0.1 -0.2\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "camera.txt:1");
  DatasetConfig bad;
  bad.depth_correction = -1.0;
  EXPECT_INPUT_ERROR(open_dataset(folder.path(), bad), "depth correction");
}

TEST(CameraPresets, NamesAndFolderNames) {
  EXPECT_EQ(tum_camera_in_name("/data/rgbd_dataset_freiburg1_xyz"), CameraPreset::TumFr1);
  EXPECT_EQ(tum_camera_in_name("/data/rgbd_dataset_freiburg2_desk/"), CameraPreset::TumFr2);
  EXPECT_EQ(tum_camera_in_name("../shared/data/tum_fr1_rpy"), CameraPreset::TumFr1);
  EXPECT_EQ(tum_camera_in_name("FR3_office"), CameraPreset::TumFr3);
  EXPECT_EQ(tum_camera_in_name("/data/frame12"), std::nullopt);
  EXPECT_EQ(tum_camera_in_name("/data/fr12"), std::nullopt);
  EXPECT_EQ(tum_camera_in_name("/data/fr1_stuff/office"), std::nullopt) << "only the last component counts";
  for (const CameraPreset p : {CameraPreset::Auto, CameraPreset::None, CameraPreset::TumFr1,
                               CameraPreset::TumFr2, CameraPreset::TumFr3})
    EXPECT_EQ(parse_camera_preset(to_string(p)), p);
  EXPECT_INPUT_ERROR(parse_camera_preset("fr1"), "tum-fr1");
}

TEST(TumDataset, BadCameraFileNamesFileAndLine) {
  TumFolder folder;
  write_text(folder / "intrinsics.txt", "# fx fy cx cy\n517.3 516.5 318.6\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "intrinsics.txt:2");
}

TEST(TumDataset, MissingListFileIsNamed) {
  TumFolder folder;
  std::filesystem::remove(folder / "depth.txt");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "depth.txt");
}

TEST(TumDataset, MissingImageNamesListLine) {
  TumFolder folder;
  std::filesystem::remove(folder / "rgb/1.100000.png");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "rgb.txt:5");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "rgb/1.100000.png");
}

TEST(TumDataset, EmptyListFileIsNamed) {
  TumFolder folder;
  write_text(folder / "rgb.txt", "# color images\n\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "rgb.txt: no entry");
}

TEST(TumDataset, NonMonotonicTimestampsNameFileAndLine) {
  TumFolder folder;
  write_text(folder / "depth.txt",
             "1.002 depth/1.002000.png\n1.202 depth/1.202000.png\n1.102 depth/1.102000.png\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "depth.txt:3");
  write_text(folder / "depth.txt", "1.002 depth/1.002000.png\n1.002 depth/1.102000.png\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "depth.txt:2: timestamp is not greater");
}

TEST(TumDataset, MalformedListLineNamesFileAndLine) {
  TumFolder folder;
  write_text(folder / "rgb.txt", "1.0 rgb/1.000000.png\n1.1x rgb/1.100000.png\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "rgb.txt:2");
  write_text(folder / "rgb.txt", "1.0 rgb/1.000000.png extra\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "rgb.txt:1: expected 2 fields");
  write_text(folder / "rgb.txt", "nan rgb/1.000000.png\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "rgb.txt:1");
}

TEST(TumDataset, MalformedGroundTruthNamesFileAndLine) {
  TumFolder folder;
  write_text(folder / "groundtruth.txt", "0.995 1 2 3 0 0 0 1\n1.005 1 2 nan 0 0 0 1\n");
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "groundtruth.txt:2");
}

TEST(TumDataset, CorruptImageNamesFile) {
  TumFolder folder;
  write_text(folder / "rgb/1.100000.png", "not a png at all");
  const auto ds = open_dataset(folder.path());
  EXPECT_NO_THROW(ds->frame(0));
  EXPECT_INPUT_ERROR(ds->frame(1), "rgb/1.100000.png");
  write_text(folder / "depth/1.002000.png", "\x89PNG truncated");
  // The first depth image is read when opened (it fixes the image size).
  EXPECT_INPUT_ERROR(open_dataset(folder.path()), "depth/1.002000.png");
}

// A list file saved with a UTF-8 byte-order mark (Windows editors) reads as without one.
TEST(TumDataset, ByteOrderMarkInListFilesIsIgnored) {
  TumFolder folder;
  for (const char* list : {"rgb.txt", "depth.txt", "groundtruth.txt"})
    write_text(folder / list, "\xEF\xBB\xBF" + read_text_file(folder / list));
  const auto ds = open_dataset(folder.path());
  EXPECT_EQ(ds->size(), 3u);
  EXPECT_TRUE(ds->ground_truth(0).has_value());
}

// A JPEG cut short decodes partially in libjpeg, which names no file: the reader refuses it, naming it.
// A ground-truth file whose stamps match no frame (here 1000 s later) gives no poses, and says so.
TEST(TumDataset, GroundTruthMatchingNoFrameIsAWarning) {
  TumFolder folder;
  EXPECT_TRUE(open_dataset(folder.path())->warnings().empty());
  write_text(folder / "groundtruth.txt", "1000.0 1 2 3 0 0 0 1\n1000.1 1 2 3 0 0 0 1\n");
  const auto ds = open_dataset(folder.path());
  EXPECT_FALSE(ds->has_ground_truth());
  ASSERT_EQ(ds->warnings().size(), 1u);
  EXPECT_NE(ds->warnings()[0].find("groundtruth.txt: none of its 2 poses (1000.000 .. 1000.100 s)"),
            std::string::npos)
      << ds->warnings()[0];
}

TEST(TumDataset, TruncatedJpegNamesFile) {
  TempDir dir;
  const std::string path = dir / "cut.jpg";
  ASSERT_TRUE(cv::imwrite(path, cv::Mat(120, 160, CV_8UC3, cv::Scalar(10, 200, 30))));
  EXPECT_NO_THROW(read_colour(path));
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size / 2);
  EXPECT_INPUT_ERROR(read_colour(path), "cut.jpg: truncated JPEG");
}

TEST(TumDataset, ColourDepthSizeMismatchNamesFile) {
  TumFolder folder;
  write_colour(folder / "rgb/1.100000.png", make_colour(kW / 2, kH / 2, 1));
  const auto ds = open_dataset(folder.path());
  EXPECT_INPUT_ERROR(ds->frame(1), "rgb/1.100000.png: colour image is 160x120");
}

TEST(TumDataset, DepthSizeDifferentFromFirstFrameNamesFile) {
  TumFolder folder;
  write_depth(folder / "depth/1.202000.png", make_depth(kW / 2, kH / 2, 1.0f), 5000.0);
  write_colour(folder / "rgb/1.200000.png", make_colour(kW / 2, kH / 2, 2));
  const auto ds = open_dataset(folder.path());
  EXPECT_INPUT_ERROR(ds->frame(2),
                     "depth/1.202000.png: depth image is 160x120 but the first frame's is 320x240");
}

TEST(TumDataset, BlankDepthFrameIsLegal) {
  TumFolder folder;
  write_depth(folder / "depth/1.102000.png", cv::Mat::zeros(kH, kW, CV_32FC1), 5000.0);
  const auto f = open_dataset(folder.path())->frame(1);
  EXPECT_EQ(count_valid_depth(f.depth), 0u);
}

TEST(TumDataset, NoGroundTruthFile) {
  TumFolder folder;
  std::filesystem::remove(folder / "groundtruth.txt");
  const auto ds = open_dataset(folder.path());
  EXPECT_FALSE(ds->has_ground_truth());
  EXPECT_FALSE(ds->frame(0).T_world_camera.has_value());
}

TEST(TumDataset, ParseFileListReturnsLines) {
  const auto list = parse_tum_file_list("# c\n\n1.5 rgb/a.png\n2.5\trgb/b.png\r\n", "x.txt");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_DOUBLE_EQ(list[1].timestamp, 2.5);
  EXPECT_EQ(list[1].path, "rgb/b.png");
  EXPECT_EQ(list[1].line, 4u);
}

TEST(TumDataset, ParseAssociationsErrors) {
  EXPECT_INPUT_ERROR(parse_associations("1 a.png 1\n", "assoc.txt"), "assoc.txt:1: expected 4 fields");
  EXPECT_INPUT_ERROR(parse_associations("1 a.png 1 depth/a.png\n0.5 b.png 1 depth/b.png\n", "assoc.txt"),
                     "assoc.txt:2");
  EXPECT_INPUT_ERROR(parse_associations("# only a comment\n", "assoc.txt"), "assoc.txt: no entry");
  EXPECT_INPUT_ERROR(parse_associations("x a.png 1 b.png\n", "assoc.txt"), "assoc.txt:1");
}

}  // namespace
}  // namespace fdslam::io
