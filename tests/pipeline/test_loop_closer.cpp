// The loop closer on its own: what it searches for a closed sub-map (nothing for the second, which the
// odometry links, unless it started lost), and a loop near the pose guess found, verified and logged.
// Synthetic loop, exact ground truth, 320x240.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "fdslam/core/se3.hpp"
#include "fdslam/pipeline/atlas.hpp"
#include "fdslam/pipeline/loop_closer.hpp"
#include "stage_scene.hpp"

namespace fdslam::pipeline {
namespace {

/// Sub-maps keyed at frames 0, 10 and 6 (the third revisits the first's view), each holding a few frames,
/// at their true poses; the second is started lost when asked.
Atlas revisiting_atlas(const StageScene& s, const map::TsdfConfig& tsdf, bool second_lost) {
  Atlas atlas(tsdf);
  for (const auto& [key, count] : std::vector<std::pair<std::size_t, std::size_t>>{{0, 8}, {10, 3}, {6, 1}}) {
    atlas.start_submap(s.seq.frame(key), s.T_a_b(0, key), /*lost=*/second_lost && key == 10);
    for (std::size_t i = key; i < key + count; ++i) {
      const RgbdFrame f = s.seq.frame(i);
      atlas.integrate(f, f.colour, s.seq.camera(), s.T_a_b(key, i));
    }
  }
  return atlas;
}

TEST(LoopCloser, NothingIsSearchedForASubmapTheOdometryLinksAlone) {
  const StageScene s;
  const auto verifier = std::make_shared<const AlignmentVerifier>(odometry::TrackerConfig{}, s.seq.camera());
  const LoopCloser loops(LoopAlignmentConfig{}, s.seq.camera(), verifier, nullptr);
  EXPECT_FALSE(loops.search(revisiting_atlas(s, s.tsdf, false), 1))
      << "sub-map 1 has only sub-map 0 before it";
  EXPECT_TRUE(loops.search(revisiting_atlas(s, s.tsdf, true), 1))
      << "a lost sub-map 1 is aligned to sub-map 0";
  LoopAlignmentConfig off;
  off.enabled = false;
  EXPECT_FALSE(
      LoopCloser(off, s.seq.camera(), verifier, nullptr).search(revisiting_atlas(s, s.tsdf, false), 2))
      << "dense loops off and no place database";
}

// Sub-map 2's keyframe sees sub-map 0's view: from the back-end's (slightly wrong) poses, the search finds
// the loop, corrects it to the true relative pose, and logs it as found near the pose guess.
TEST(LoopCloser, ALoopNearThePoseGuessIsFoundVerifiedAndLogged) {
  const StageScene s;
  const Atlas atlas = revisiting_atlas(s, s.tsdf, false);
  const auto verifier = std::make_shared<const AlignmentVerifier>(odometry::TrackerConfig{}, s.seq.camera());
  const LoopCloser loops(LoopAlignmentConfig{}, s.seq.camera(), verifier, nullptr);
  const LoopCloser::Search search = loops.search(atlas, 2);
  ASSERT_TRUE(search);
  Pose off = Pose::Identity();
  off.translation() = Vec3(0.02, -0.01, 0.015);
  const std::vector<Pose> poses = {atlas.submap(0).T_world_submap, atlas.submap(1).T_world_submap,
                                   atlas.submap(2).T_world_submap * off};
  const std::vector<backend::RelativePoseConstraint> found = search(poses);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].from, 0);
  EXPECT_EQ(found[0].to, 2);
  const PoseError error = pose_error(s.T_a_b(0, 6), found[0].T_from_to);
  EXPECT_LT(error.translation, 0.005) << "the 2.7 cm offset is corrected";
  EXPECT_LT(error.rotation_deg, 0.3);
  const std::vector<LoopCandidate> logged = loops.candidates();
  ASSERT_EQ(logged.size(), 1u);
  EXPECT_EQ(logged[0].rank, -1) << "found near the pose guess";
  EXPECT_TRUE(logged[0].accepted);
  EXPECT_TRUE(loops.timings().empty()) << "no learned path without a place database";
}

// Fault injection: a candidate 0.5 m and 15 degrees off the pose guess, fed to the verification, is not
// accepted at a wrong pose (refused, or corrected to the truth); fed straight to the back-end it is.
TEST(LoopCloser, AnInjectedWrongCandidateIsRefusedByTheVerificationAndPassedWithoutIt) {
  const StageScene s;
  const Atlas atlas = revisiting_atlas(s, s.tsdf, false);
  const auto verifier = std::make_shared<const AlignmentVerifier>(odometry::TrackerConfig{}, s.seq.camera());
  const std::vector<Pose> poses = {atlas.submap(0).T_world_submap, atlas.submap(1).T_world_submap,
                                   atlas.submap(2).T_world_submap};
  for (const bool skip : {false, true}) {
    LoopAlignmentConfig config;
    config.enabled = false;  // the injected candidate alone
    config.inject.every = 2;
    config.inject.skip_verification = skip;
    const LoopCloser loops(config, s.seq.camera(), verifier, nullptr);
    const auto found = loops.search(atlas, 2)(poses);
    const std::vector<LoopCandidate> logged = loops.candidates();
    ASSERT_EQ(logged.size(), 1u);
    EXPECT_EQ(logged[0].rank, -2);
    EXPECT_EQ(logged[0].candidate, 0);
    if (skip) {
      ASSERT_EQ(found.size(), 1u) << "straight into the back-end";
      EXPECT_GT(pose_error(s.T_a_b(0, 6), found[0].T_from_to).translation, 0.4);
      continue;
    }
    std::cout << "injected candidate: " << (logged[0].accepted ? "accepted" : logged[0].reason) << "\n";
    for (const auto& c : found)
      EXPECT_LT(pose_error(s.T_a_b(0, 6), c.T_from_to).translation, 0.01) << "accepted only where it is right";
  }
}

// A loop must agree with the odometry chain between its sub-maps within the drift the chain can have;
// across a loss, within what the camera can have moved while lost; two loops of one sub-map must agree
// with each other.
TEST(LoopCloser, ALoopThatDisagreesWithTheOdometryOrAnotherLoopIsRefused) {
  std::vector<Pose> poses(5, Pose::Identity());
  for (int i = 0; i < 5; ++i) poses[std::size_t(i)].translation() = Vec3(0.5 * i, 0.0, 0.0);  // 2 m of path
  OdometryBound bound;
  bound.translation_per_metre = 0.2;  // 0.1 m + 0.2 m/m: 0.5 m over 2 m
  const MotionLimits motion;          // 0.2 m + 2 m/s
  const std::vector<double> linked(5, 0.0);
  const Chain chain{poses, linked, bound, motion};
  Pose close = poses[0].inverse() * poses[4];
  close.translation() += Vec3(0.0, 0.3, 0.0);
  EXPECT_EQ(odometry_disagreement(0, 4, close, chain), "");
  Pose far = close;
  far.translation() += Vec3(0.0, 0.5, 0.0);  // 0.8 m off
  EXPECT_NE(odometry_disagreement(0, 4, far, chain), "");
  EXPECT_NE(odometry_disagreement(2, 4, close, chain), "") << "0.3 m is too much over 1 m";
  std::vector<double> lost = linked;
  lost[3] = 1.0;  // sub-map 3 started after a second lost: its link to 2 is a guess, up to 2.2 m
  EXPECT_EQ(odometry_disagreement(0, 4, far, {poses, lost, bound, motion}), "");
  Pose other_room = poses[0].inverse() * poses[4];
  other_room.translation() += Vec3(5.0, 0.0, 0.0);
  EXPECT_NE(odometry_disagreement(0, 4, other_room, {poses, lost, bound, motion}), "")
      << "5 m in a second is more than the camera can move";
  lost[3] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(odometry_disagreement(0, 4, other_room, {poses, lost, bound, motion}), "") << "lost for how long?";
  // Two loops of sub-map 4, from sub-maps 0 and 1: the same place for it, or one 5 m off (another room).
  const Pose from_1 = poses[1].inverse() * poses[4];
  EXPECT_EQ(loops_disagree(0, poses[0].inverse() * poses[4], 1, from_1, chain), "");
  Pose shifted = from_1;
  shifted.translation() += Vec3(5.0, 0.0, 0.0);
  EXPECT_NE(loops_disagree(0, poses[0].inverse() * poses[4], 1, shifted, chain), "");
  EXPECT_NE(loops_disagree(1, shifted, 0, poses[0].inverse() * poses[4], chain), "");
}

}  // namespace
}  // namespace fdslam::pipeline
