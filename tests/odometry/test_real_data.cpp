// Frame-to-frame tracking on the real sequences (bench/odometry/frame_to_frame.hpp: frame i against the
// surface of frame i-1, at 320x240 as the pipeline runs), checked loosely against the ground truth. Its
// timings are bench_frame_to_frame's.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "fdslam/io/dataset.hpp"
#include "frame_to_frame.hpp"
#include "test_data.hpp"

namespace fdslam::odometry {
namespace {

using bench::percentile;
using bench::run_frame_to_frame;

std::unique_ptr<io::Dataset> open_fr1_rpy(const std::string& folder) {
  io::DatasetConfig config;
  PinholeCamera c;
  c.fx = 517.3, c.fy = 516.5, c.cx = 318.6, c.cy = 255.3;
  config.intrinsics = c;
  return io::open_dataset(folder, config);
}

TEST(RealData, RedKitchenFrameToFrameIsAccurate) {
  FDSLAM_REQUIRE_DATA(folder, "7scenes_redkitchen");
  const bench::FrameToFrameStats s = run_frame_to_frame(*io::open_dataset(folder.string()), 20);
  EXPECT_TRUE(s.lost.empty());
  EXPECT_EQ(s.translation_mm.size(), 19u);
  EXPECT_LT(percentile(s.translation_mm, 0.5), 10.0);
  EXPECT_LT(percentile(s.rotation_deg, 0.5), 0.5);
}

TEST(RealData, Fr1RpyFrameToFrameIsAccurate) {
  FDSLAM_REQUIRE_DATA(folder, "tum_fr1_rpy");
  const bench::FrameToFrameStats s = run_frame_to_frame(*open_fr1_rpy(folder.string()), 20);
  EXPECT_GE(s.translation_mm.size(), 17u) << "at most 2 of the 19 pairs lost";
  EXPECT_LT(percentile(s.translation_mm, 0.5), 15.0);
  EXPECT_LT(percentile(s.rotation_deg, 0.5), 1.0);
}

}  // namespace
}  // namespace fdslam::odometry
