// The atlas's segments and anchoring, on poses alone (blank keyframes): which sub-maps share an anchoring,
// how a relocalisation, a loop or the back-end moves them, and which frames have a known pose.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fdslam/core/se3.hpp"
#include "fdslam/pipeline/atlas.hpp"

namespace fdslam::pipeline {
namespace {

constexpr double kPi = 3.14159265358979323846;

Pose pose(double x, double y, double z, double yaw_deg) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_deg * kPi / 180.0, Vec3::UnitY()).toRotationMatrix();
  T.translation() = Vec3(x, y, z);
  return T;
}

RgbdFrame blank_frame(std::size_t index) {
  RgbdFrame f;
  f.index = index;
  f.timestamp = 1.0 + double(index) / 30.0;
  f.colour = cv::Mat(6, 8, CV_8UC3, cv::Scalar(0, 0, 0));
  f.depth = cv::Mat(6, 8, CV_32FC1, cv::Scalar(0.0f));
  return f;
}

/// Sub-maps started at `poses`, lost where `lost` says; frame i starts sub-map i.
Atlas atlas_of(const std::vector<Pose>& poses, const std::vector<bool>& lost) {
  Atlas atlas{map::TsdfConfig{}};
  for (std::size_t i = 0; i < poses.size(); ++i) atlas.start_submap(blank_frame(i), poses[i], lost[i]);
  return atlas;
}

void expect_near(const Pose& a, const Pose& b, double tolerance) {
  EXPECT_LE((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), tolerance);
}

TEST(Atlas, ASegmentRunsFromOneLossToTheNextAndOnlyTheFirstIsAnchored) {
  const Atlas atlas =
      atlas_of({pose(0, 0, 0, 0), pose(1, 0, 0, 10), pose(5, 0, 0, 0), pose(6, 0, 0, 0), pose(9, 0, 0, 0)},
               {false, false, true, false, true});
  ASSERT_EQ(atlas.submaps().size(), 5u);
  const std::vector<bool> anchored = {true, true, false, false, false};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(atlas.submap(i).anchored, anchored[i]) << i;
  EXPECT_EQ(atlas.segment_of(0).first, 0u);
  EXPECT_EQ(atlas.segment_of(1).end, 2u);
  EXPECT_EQ(atlas.segment_of(3).first, 2u);
  EXPECT_EQ(atlas.segment_of(2).end, 4u);
  EXPECT_EQ(atlas.segment_of(4).first, 4u);
  EXPECT_EQ(atlas.segment_of(4).end, 5u);
  EXPECT_EQ(atlas.unanchored_segment_start(), 4u) << "the last loss started the segment being tracked";
  EXPECT_TRUE(atlas.started());
}

// A relocalisation puts the active sub-map at T_world_target * T_target_active and moves the rest of its
// segment with it, keeping the odometry between them; the anchored part does not move.
TEST(Atlas, AnchoringMovesTheWholeUnanchoredSegmentRigidly) {
  Atlas atlas = atlas_of({pose(0, 0, 0, 0), pose(1, 0, 0, 20), pose(7, 1, 0, 5), pose(7.5, 1, 0.2, 15)},
                         {false, false, true, false});
  const Pose T_2_3 = atlas.submap(2).T_world_submap.inverse() * atlas.submap(3).T_world_submap;
  const Pose before_0 = atlas.submap(0).T_world_submap, before_1 = atlas.submap(1).T_world_submap;
  const Pose T_target_active = pose(0.3, 0.0, 0.1, -30);
  atlas.anchor_segment(1, T_target_active);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(atlas.submap(i).anchored) << i;
  expect_near(atlas.submap(3).T_world_submap, before_1 * T_target_active, 1e-12);
  expect_near(atlas.submap(2).T_world_submap.inverse() * atlas.submap(3).T_world_submap, T_2_3, 1e-12);
  expect_near(atlas.submap(0).T_world_submap, before_0, 0.0);
  expect_near(atlas.submap(1).T_world_submap, before_1, 0.0);
}

// The link into a sub-map that started lost is a guess until both sides are anchored: relocalising the
// newer segment (sub-map 3, to sub-map 0) does not measure where it is relative to an older segment still
// unanchored (sub-maps 1-2); relocalising a segment right after an anchored one does.
TEST(Atlas, ALinkAcrossALossIsAGuessUntilBothSidesAreAnchored) {
  Atlas atlas = atlas_of({pose(0, 0, 0, 0), pose(1, 0, 0, 0), pose(2, 0, 0, 0), pose(3, 0, 0, 0)},
                         {false, true, false, true});
  EXPECT_EQ(atlas.guessed_link_s(0), 0.0);
  EXPECT_GT(atlas.guessed_link_s(1), 0.0);
  EXPECT_EQ(atlas.guessed_link_s(2), 0.0) << "odometry";
  EXPECT_GT(atlas.guessed_link_s(3), 0.0);
  atlas.anchor_segment(0, pose(3, 0, 0, 0));
  ASSERT_TRUE(atlas.submap(3).anchored);
  ASSERT_FALSE(atlas.submap(2).anchored);
  EXPECT_GT(atlas.guessed_link_s(3), 0.0) << "sub-map 2 is still where it was guessed";

  Atlas next = atlas_of({pose(0, 0, 0, 0), pose(1, 0, 0, 0)}, {false, true});
  next.anchor_segment(0, pose(1, 0, 0, 0));
  EXPECT_EQ(next.guessed_link_s(1), 0.0);
}

// A frame's pose is its sub-map's pose times its own; it is known only in an anchored sub-map and when the
// frame had depth (a frame lost for want of depth keeps a guess).
TEST(Atlas, OnlyFramesInAnchoredSubmapsHaveAKnownPose) {
  Atlas atlas = atlas_of({pose(0, 0, 0, 0), pose(2, 0, 0, 30)}, {false, true});
  FrameRecord in_0, in_1, no_depth, before_map;
  in_0.submap = 0, in_0.index = 0, in_0.T_submap_camera = pose(0.1, 0, 0, 5);
  in_1.submap = 1, in_1.index = 1, in_1.T_submap_camera = pose(0, 0.1, 0, 0);
  no_depth = in_0, no_depth.index = 2, no_depth.lost = true,
  no_depth.lost_reason = odometry::LostReason::NoDepth;
  before_map.submap = -1, before_map.index = 3;
  for (const FrameRecord& f : {in_0, in_1, no_depth, before_map}) atlas.add_frame(f);
  EXPECT_TRUE(atlas.pose_known(in_0));
  EXPECT_FALSE(atlas.pose_known(in_1)) << "sub-map 1 is unanchored";
  EXPECT_FALSE(atlas.pose_known(no_depth));
  EXPECT_FALSE(atlas.pose_known(before_map));
  expect_near(atlas.T_world_camera(in_1), atlas.submap(1).T_world_submap * in_1.T_submap_camera, 0.0);
  expect_near(atlas.T_world_camera(before_map), Pose::Identity(), 0.0);
  ASSERT_EQ(atlas.trajectory().size(), 1u);
  EXPECT_DOUBLE_EQ(atlas.tracked_fraction(), 0.25);
  EXPECT_EQ(atlas.lost_frames(), 1u);
}

// How long the camera was lost before the unanchored segment: from the last tracked frame of an anchored
// sub-map to the segment's first frame (frames 0-2 tracked in sub-map 0, 3-4 lost, sub-map 1 from frame 5).
TEST(Atlas, TheLostIntervalRunsFromTheLastTrackedFrameToTheSegmentsFirst) {
  Atlas atlas{map::TsdfConfig{}};
  atlas.start_submap(blank_frame(0), Pose::Identity(), false);
  EXPECT_FALSE(std::isfinite(atlas.lost_interval_s())) << "nothing was lost";
  for (std::size_t i = 0; i < 5; ++i) {
    FrameRecord f;
    f.index = i;
    f.timestamp = blank_frame(i).timestamp;
    f.lost = i >= 3;
    atlas.add_frame(f);
  }
  atlas.start_submap(blank_frame(5), pose(1, 0, 0, 0), /*lost=*/true);
  FrameRecord first;
  first.index = 5, first.timestamp = blank_frame(5).timestamp, first.submap = 1;
  atlas.add_frame(first);
  EXPECT_NEAR(atlas.lost_interval_s(), 3.0 / 30.0, 1e-12) << "frame 2 to frame 5";
  // Tracked frames of the unanchored sub-map measured their motion: they add nothing; a second loss adds.
  for (std::size_t i = 6; i < 9; ++i) {
    FrameRecord f;
    f.index = i, f.timestamp = blank_frame(i).timestamp, f.submap = 1, f.lost = i == 8;
    atlas.add_frame(f);
  }
  EXPECT_NEAR(atlas.lost_interval_s(), 4.0 / 30.0, 1e-12) << "frames 2-5, then 7-8";
}

// The constant-velocity guess repeats the last step (in the world frame); with one frame it is that frame.
TEST(Atlas, TheNextFrameIsPredictedAtConstantVelocity) {
  Atlas atlas = atlas_of({pose(0, 0, 0, 0)}, {false});
  FrameRecord a, b;
  a.T_submap_camera = pose(0.1, 0, 0, 2);
  atlas.add_frame(a);
  expect_near(atlas.predict_T_world_camera(), a.T_submap_camera, 1e-15);
  b.T_submap_camera = pose(0.2, 0, 0.05, 6);
  atlas.add_frame(b);
  const Pose step = a.T_submap_camera.inverse() * b.T_submap_camera;
  expect_near(atlas.predict_T_world_camera(), b.T_submap_camera * step, 1e-12);
}

// The back-end optimised the first sub-maps: they take its poses, the later ones move rigidly with the
// newest optimised one.
TEST(Atlas, OptimisedPosesMoveTheSubmapsNotYetOptimisedWithTheNewest) {
  Atlas atlas = atlas_of({pose(0, 0, 0, 0), pose(1, 0, 0, 10), pose(2, 0, 0, 20)}, {false, false, false});
  const Pose T_1_2 = atlas.submap(1).T_world_submap.inverse() * atlas.submap(2).T_world_submap;
  const std::vector<Pose> optimised = {pose(0, 0, 0, 0), pose(1.05, 0.02, 0, 11)};
  atlas.apply_optimised_poses(optimised);
  expect_near(atlas.submap(1).T_world_submap, optimised[1], 1e-12);
  expect_near(atlas.submap(1).T_world_submap.inverse() * atlas.submap(2).T_world_submap, T_1_2, 1e-12);
}

// At the end: an accepted loop between an unanchored segment and the map anchors that segment (at the
// back-end's poses); a rejected one does not. A segment never anchored that holds more tracked frames than
// the map replaces it, the world moving to its first keyframe.
TEST(Atlas, AnAcceptedLoopAnchorsASegmentAndTheLargestMapIsKept) {
  const std::vector<Pose> poses = {pose(0, 0, 0, 0), pose(3, 0, 0, 0), pose(3.5, 0, 0, 10), pose(8, 0, 0, 0),
                                   pose(8.5, 0, 0, 0)};
  const std::vector<bool> lost = {false, true, false, true, false};
  {
    Atlas atlas = atlas_of(poses, lost);
    LoopCandidate rejected, accepted;
    rejected.submap = 4, rejected.candidate = 0, rejected.accepted = false;
    accepted.submap = 2, accepted.candidate = 0, accepted.accepted = true, accepted.inliers = 40;
    const std::vector<RelocalisationEvent> events = atlas.anchor_by_loops({rejected, accepted});
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].by, RelocalisationEvent::By::Loop);
    EXPECT_EQ(events[0].submap, 2);
    EXPECT_EQ(events[0].target, 0);
    EXPECT_TRUE(atlas.submap(1).anchored && atlas.submap(2).anchored) << "the whole segment";
    EXPECT_FALSE(atlas.submap(3).anchored || atlas.submap(4).anchored);
    EXPECT_EQ(atlas.relocalisations().size(), 1u);
  }
  {
    Atlas atlas = atlas_of(poses, lost);
    FrameRecord f;
    for (int s : {0, 3, 3, 4, 4, 1}) {
      f.submap = s;
      atlas.add_frame(f);
    }
    EXPECT_TRUE(atlas.keep_the_largest_map()) << "4 frames in sub-maps 3-4 against 1 in the map";
    for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(atlas.submap(i).anchored, i >= 3) << i;
    expect_near(atlas.submap(3).T_world_submap, Pose::Identity(), 1e-12);
    expect_near(atlas.submap(3).T_world_submap.inverse() * atlas.submap(4).T_world_submap,
                poses[3].inverse() * poses[4], 1e-12);
    EXPECT_FALSE(atlas.keep_the_largest_map()) << "it is the map now";
  }
}

}  // namespace
}  // namespace fdslam::pipeline
