// pipeline::PlaceDatabase on the synthetic loop with exact ground truth: a sub-map of a place seen before
// (from 0.3 m away) is found among the older ones and aligned; one of another place is not accepted.
#include <gtest/gtest.h>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/pipeline/place_recognition.hpp"
#include "fdslam/sim/render.hpp"
#include "fdslam/sim/scene.hpp"
#include "fdslam/sim/synth_config.hpp"
#include "fdslam/sim/trajectory.hpp"

namespace fdslam::pipeline {
namespace {

struct Loop {
  sim::SynthConfig config;
  sim::Scene scene = sim::make_default_scene(1);
  std::vector<Pose> poses;
  Loop() {
    config.width = 320;
    config.height = 240;
    poses = sim::trajectory(config);
  }
  RgbdFrame frame(std::size_t i) const {
    return sim::render_frame(scene, config.camera(), poses[i], false, 1, {});
  }
  /// Frames first..first+count-1 fused in the frame of `first` (the sub-map's keyframe).
  std::shared_ptr<const map::VolumeHandle> submap(std::size_t first, std::size_t count = 10) const {
    auto v = std::make_unique<map::TsdfVolume>(map::TsdfConfig{});
    for (std::size_t i = first; i < first + count; ++i) {
      const RgbdFrame f = frame(i);
      v->integrate(f.depth, f.colour, config.camera(), poses[first].inverse() * poses[i]);
    }
    return std::make_shared<map::VolumeHandle>(std::move(*v));
  }
};

TEST(PlaceRecognition, FindsAndAlignsASubmapOfAPlaceSeenBefore) {
  const Loop loop;
  const PinholeCamera camera = loop.config.camera();
  const AlignmentVerifier verifier({}, camera);
  // Sub-maps by id: 0 and 2 see the loop's start (frames 0-9 and 20-29), 1 and 3 the far side (300-309
  // and 320-329). Sub-map 3's candidates are 0 (another place: never accepted) and 1.
  const std::size_t first[] = {0, 300, 20, 320};
  VolumeHandles volumes;
  PlaceDatabase db(PlaceRecognitionConfig{});
  LoopLog loop_log;
  std::vector<backend::RelativePoseConstraint> found;
  for (int k = 0; k < 4; ++k) {
    volumes.push_back(loop.submap(first[k]));
    const RgbdFrame kf = loop.frame(first[k]);
    const auto pyramid =
        odometry::build_pyramid(kf.depth, kf.colour, camera, verifier.tracker().config().levels,
                                cv::Size(camera.width, camera.height));
    for (const auto& c : db.add_submap(k, {volumes, pyramid, {}, verifier}, 0.005, 0.002, loop_log))
      found.push_back(c);
  }
  const std::vector<LoopCandidate> log = loop_log.entries();
  ASSERT_EQ(log.size(), 3u) << "sub-map 2's only candidate is 0 (1 is its predecessor); 3 has 0 and 1";
  EXPECT_EQ(log[0].candidate, 0);
  for (const LoopCandidate& c : log) {
    std::cout << c.submap << " -> " << c.candidate << ": rank " << c.rank << ", distance " << c.distance
              << ", " << c.inliers << " inliers of " << c.matches << " matches, overlap " << c.inlier_fraction
              << (c.accepted ? ", accepted" : ", rejected: " + c.reason) << "\n";
    if (c.submap == 3 && c.candidate == 0) {
      EXPECT_FALSE(c.accepted) << "another place";
    }
  }
  ASSERT_GE(found.size(), 1u) << log[0].reason << ", " << log[0].inliers << " inliers of " << log[0].matches;
  for (const auto& f : found) {
    const Pose truth = loop.poses[first[f.from]].inverse() * loop.poses[first[f.to]];
    const Pose error = truth.inverse() * f.T_from_to;
    EXPECT_LT(error.translation().norm(), 0.02) << f.from << " -> " << f.to;
    EXPECT_LT(rotation_angle(error.linear()), 1.0 * M_PI / 180.0) << f.from << " -> " << f.to;
  }
  EXPECT_EQ(found[0].from, 0);
  EXPECT_EQ(found[0].to, 2);
  EXPECT_EQ(db.timings().size(), 4u);
  EXPECT_GT(db.timings()[0].describe_ms, 0.0);
}

// The end of the loop: sub-map 2 is frames 540-599, its keyframe (frame 540) still short of the start
// and seeing little of sub-map 0 (frames 0-9), while sub-map 0's keyframe sees what sub-map 2 holds from
// its last frames. Verified from sub-map 2's keyframe alone the loop is rejected (small overlap); the other
// way accepts it, at the ground-truth pose.
TEST(PlaceRecognition, ALoopIsVerifiedFromTheCandidatesKeyframeToo) {
  const Loop loop;
  const PinholeCamera camera = loop.config.camera();
  const AlignmentVerifier verifier({}, camera);
  const std::size_t first[] = {0, 300, 540}, count[] = {10, 10, 60};
  VolumeHandles volumes;
  std::vector<odometry::FramePyramid> pyramids;
  for (int k = 0; k < 3; ++k) {
    volumes.push_back(loop.submap(first[k], count[k]));
    const RgbdFrame kf = loop.frame(first[k]);
    pyramids.push_back(odometry::build_pyramid(kf.depth, kf.colour, camera,
                                               verifier.tracker().config().levels,
                                               cv::Size(camera.width, camera.height)));
  }
  const auto pyramid_of = [&](int j) { return pyramids[std::size_t(j)]; };
  for (const bool both_ways : {false, true}) {
    PlaceDatabase db(PlaceRecognitionConfig{});
    LoopLog loop_log;
    std::vector<backend::RelativePoseConstraint> found;
    for (int k = 0; k < 3; ++k)
      for (const auto& c :
           db.add_submap(k,
                         {volumes, pyramids[std::size_t(k)],
                          both_ways ? pyramid_of : std::function<odometry::FramePyramid(int)>{}, verifier},
                         0.005, 0.002, loop_log))
        found.push_back(c);
    const std::vector<LoopCandidate> log = loop_log.entries();
    ASSERT_EQ(log.size(), 1u) << "sub-map 2's only candidate is 0";
    const LoopCandidate& c = log[0];
    std::cout << c.submap << " -> " << c.candidate << ": " << c.inliers << " inliers, overlap "
              << c.inlier_fraction << ", the other way " << c.reverse_inlier_fraction
              << (c.accepted ? ", accepted" : ", rejected: " + c.reason) << "\n";
    ASSERT_TRUE(c.tracked) << c.reason << ", " << c.inliers << " RANSAC inliers";
    EXPECT_LT(c.inlier_fraction, 0.3) << "the keyframe of sub-map 2 sees little of sub-map 0";
    if (!both_ways) {
      EXPECT_FALSE(c.accepted);
      EXPECT_EQ(c.reason, "small overlap");
      EXPECT_TRUE(found.empty());
      continue;
    }
    EXPECT_GE(c.reverse_inlier_fraction, 0.3);
    ASSERT_EQ(found.size(), 1u);
    const Pose error = (loop.poses[0].inverse() * loop.poses[540]).inverse() * found[0].T_from_to;
    EXPECT_LT(error.translation().norm(), 0.02);
    EXPECT_LT(rotation_angle(error.linear()), 1.0 * M_PI / 180.0);
  }
}

TEST(PlaceRecognition, AMissingModelIsNamed) {
  PlaceRecognitionConfig c;
  c.model = "/nonexistent/model.pt";
  try {
    PlaceDatabase db(c);
    FAIL() << "loaded a missing model";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.pt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("place_recognition.enabled: false"), std::string::npos) << e.what();
  }
  c = {};
  c.candidates = 0;
  EXPECT_THROW(c.validate(), InputError);
}

}  // namespace
}  // namespace fdslam::pipeline
