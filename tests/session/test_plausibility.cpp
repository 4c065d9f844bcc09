#include <gtest/gtest.h>

#include <string>

#include "fdslam/core/error.hpp"
#include "fdslam/session/plausibility.hpp"

namespace fdslam::session {
namespace {

bool has(const std::vector<std::string>& warnings, const std::string& text) {
  for (const auto& w : warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

TEST(Plausibility, AKinectLikeSequenceGetsNoWarning) {
  const SensorSample ok{PinholeCamera{}, 5000.0, 1.8};
  EXPECT_TRUE(plausibility_warnings(ok).empty());
}

// Millimetre depth read at TUM's 1/5000: a fifth of the true distance, and the scale that fixes it.
TEST(Plausibility, MillimetreDepthReadAsTumNamesTheFix) {
  const auto w = plausibility_warnings({PinholeCamera{}, 5000.0, 0.4});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(has(w, "the median depth is 0.40 m, nearer than RGB-D cameras see")) << w[0];
  EXPECT_TRUE(has(w, "--depth-scale 1000 would make it 2.00 m")) << w[0];
  const auto far = plausibility_warnings({PinholeCamera{}, 500.0, 19.0});  // --depth-scale 500 on TUM
  EXPECT_TRUE(has(far, "farther than RGB-D cameras see")) << far[0];
  EXPECT_TRUE(has(far, "--depth-scale 5000 would make it 1.90 m")) << far[0];
  const auto metres = plausibility_warnings({PinholeCamera{}, 5000.0, 3.0 / 5000.0});  // whole metres
  ASSERT_EQ(metres.size(), 1u);
  EXPECT_TRUE(has(metres, "stored as whole metres, --depth-scale 1 would make it 3.00 m")) << metres[0];
}

TEST(Plausibility, ImpossibleIntrinsicsAreNamed) {
  PinholeCamera wide;
  wide.fx = wide.fy = 1.0;
  EXPECT_TRUE(has(plausibility_warnings({wide, 5000.0, 2.0}), "field of view is 179.6 deg"));
  PinholeCamera narrow;
  narrow.fx = narrow.fy = 1e9;
  EXPECT_TRUE(has(plausibility_warnings({narrow, 5000.0, 2.0}), "field of view is 0.0 deg"));
  PinholeCamera off;
  off.cx = 30.0;
  EXPECT_TRUE(has(plausibility_warnings({off, 5000.0, 2.0}), "principal point (30, 239.5) is far"));
}

// A Kinect frame at 1 cm voxels takes a few MB; fx = 1 px (each pixel metres wide) or 0.5 mm voxels take
// gigabytes, and are refused.
TEST(Plausibility, ExplodingMapSettingsAreRefused) {
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(2.0f));
  const PinholeCamera kinect;
  map::TsdfConfig tsdf;
  const double normal = estimated_frame_map_bytes(depth, kinect, tsdf);
  EXPECT_GT(normal, 1e6);
  EXPECT_LT(normal, 1e8);
  EXPECT_NO_THROW(refuse_exploding_map(depth, kinect, tsdf, 4e9, "frame.png"));
  PinholeCamera fx1 = kinect;
  fx1.fx = fx1.fy = 1.0;
  EXPECT_GT(estimated_frame_map_bytes(depth, fx1, tsdf), 1e12);
  try {
    refuse_exploding_map(depth, fx1, tsdf, 4e9, "frame.png");
    ADD_FAILURE() << "not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame.png: integrating this frame alone would take about"),
              std::string::npos)
        << e.what();
  }
  tsdf.voxel_size = 0.0005;
  EXPECT_THROW(refuse_exploding_map(depth, kinect, tsdf, 4e9, "frame.png"), InputError);
  EXPECT_NEAR(median_valid_depth(depth), 2.0, 1e-9);
}

}  // namespace
}  // namespace fdslam::session
