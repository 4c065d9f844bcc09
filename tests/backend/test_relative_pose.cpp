#include <gtest/gtest.h>

#include <random>

#include "fdslam/backend/bundle_adjustment.hpp"
#include "synthetic_ba.hpp"

namespace fdslam::backend {
namespace {

using testing::pose_error;

TEST(RelativePose, AloneItPlacesAKeyframeExactly) {
  std::mt19937 rng(7);
  BaProblem p;
  p.T_world_keyframe = {testing::perturb(Pose::Identity(), 1.0, 30.0, rng), Pose::Identity()};
  p.keyframe_fixed = {true, false};
  const Pose T_01 = testing::perturb(Pose::Identity(), 0.2, 8.0, rng);
  p.relative_poses.push_back({0, 1, T_01, 0.01, 0.01});
  const BaSummary summary = solve(p);
  ASSERT_TRUE(summary.usable) << summary.report;
  const auto e = pose_error(p.T_world_keyframe[0] * T_01, p.T_world_keyframe[1]);
  EXPECT_LT(e.translation, 1e-9);
  EXPECT_LT(e.rotation_deg, 1e-7);
}

/// The synthetic scene plus keyframe 10 with no observations, 8 cm / 4 deg off, between keyframes 9 and 0.
testing::SyntheticBa scene_with_blind_keyframe(bool constrained) {
  testing::SyntheticBa s = testing::make_synthetic();
  std::mt19937 rng(8);
  const Pose truth = testing::perturb(s.T_world_keyframe_true[9], 0.1, 10.0, rng);
  s.T_world_keyframe_true.push_back(truth);
  s.problem.T_world_keyframe.push_back(testing::perturb(truth, 0.08, 4.0, rng));
  s.problem.keyframe_fixed.push_back(false);
  if (constrained) {
    s.problem.relative_poses.push_back({9, 10, s.T_world_keyframe_true[9].inverse() * truth, 0.01, 0.01});
    s.problem.relative_poses.push_back({10, 0, truth.inverse() * s.T_world_keyframe_true[0], 0.01, 0.01});
  }
  return s;
}

TEST(RelativePose, HoldsAKeyframeWithoutObservationsInPlace) {
  testing::SyntheticBa s = scene_with_blind_keyframe(true);
  const BaSummary summary = solve(s.problem);
  ASSERT_TRUE(summary.usable) << summary.report;
  const auto e = pose_error(s.T_world_keyframe_true[10], s.problem.T_world_keyframe[10]);
  std::cout << "blind keyframe error " << e.translation * 1e3 << " mm / " << e.rotation_deg << " deg\n";
  EXPECT_LT(e.translation, 1.5e-3);
  EXPECT_LT(e.rotation_deg, 0.03);
  EXPECT_LT(testing::accuracy(s).worst_pose.translation, 3.5e-3);
}

TEST(RelativePose, WithoutConstraintsAKeyframeWithoutObservationsIsLeftAsItIs) {
  testing::SyntheticBa s = scene_with_blind_keyframe(false);
  const Pose before = s.problem.T_world_keyframe[10];
  ASSERT_TRUE(solve(s.problem).usable);
  EXPECT_TRUE(s.problem.T_world_keyframe[10].isApprox(before, 0.0));
}

TEST(RelativePose, SigmasWeighTwoConflictingMeasurements) {
  // Keyframe 2 measured from fixed keyframes 0 and 1 at x = 1.0 and x = 1.1 (world), sigmas 1 cm and 2 cm:
  // the weighted mean is x = (1.0 / 1 + 1.1 / 4) / (1 + 1 / 4) = 1.02.
  BaProblem p;
  p.T_world_keyframe.assign(3, Pose::Identity());
  p.keyframe_fixed = {true, true, false};
  Pose a = Pose::Identity(), b = Pose::Identity();
  a.translation() = Vec3(1.0, 0.0, 0.0);
  b.translation() = Vec3(1.1, 0.0, 0.0);
  p.relative_poses = {{0, 2, a, 0.01, 0.01}, {1, 2, b, 0.02, 0.01}};
  ASSERT_TRUE(solve(p).usable);
  EXPECT_NEAR(p.T_world_keyframe[2].translation().x(), 1.02, 1e-6);  // Levenberg-Marquardt tolerances
}

/// A pose graph: 24 keyframes on a 3 m circle with exact odometry between neighbours (sigmas 5 mm / 0.002
/// rad, as the pipeline's), one right loop 23 -> 0, and one wrong loop 12 -> 0 that is 0.5 m and 15 deg off
/// the truth (an ~100-sigma outlier). Returns the worst keyframe error after the solve.
double worst_error_with_a_wrong_loop(double robust_scale, bool with_wrong_loop) {
  constexpr int kN = 24;
  std::vector<Pose> truth;
  for (int i = 0; i < kN; ++i) {
    const double a = 2.0 * 3.14159265358979 * i / kN;
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
    T.translation() = Vec3(3.0 * std::cos(a), 3.0 * std::sin(a), 0.1 * std::sin(3 * a));
    truth.push_back(T);
  }
  BaProblem p;
  p.T_world_keyframe = truth;
  p.keyframe_fixed.assign(kN, false);
  p.keyframe_fixed[0] = true;
  for (int i = 1; i < kN; ++i) p.relative_poses.push_back({i - 1, i, truth[i - 1].inverse() * truth[i], 0.005, 0.002});
  p.relative_poses.push_back({0, kN - 1, truth[0].inverse() * truth[kN - 1], 0.005, 0.002, robust_scale});
  if (with_wrong_loop) {
    Pose off = Pose::Identity();
    off.linear() = Eigen::AngleAxisd(15.0 * 3.14159265358979 / 180.0, Vec3(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
    off.translation() = Vec3(0.4, 0.2, 0.22);  // 0.5 m
    p.relative_poses.push_back({0, 12, truth[0].inverse() * truth[12] * off, 0.005, 0.002, robust_scale});
  }
  const BaSummary summary = solve(p);
  EXPECT_TRUE(summary.usable) << summary.report;
  double worst = 0.0;
  for (int i = 0; i < kN; ++i) worst = std::max(worst, pose_error(truth[i], p.T_world_keyframe[i]).translation);
  return worst;
}

TEST(RelativePose, ARobustLoopLossKeepsAWrongLoopFromBendingTheMap) {
  const double plain = worst_error_with_a_wrong_loop(0.0, true);
  const double robust = worst_error_with_a_wrong_loop(1.0, true);
  std::cout << "worst keyframe error with a 0.5 m / 15 deg wrong loop: " << plain * 1e3 << " mm plain, "
            << robust * 1e3 << " mm with the Cauchy loss\n";
  EXPECT_GT(plain, 0.05) << "without the loss the wrong loop bends the map";
  EXPECT_LT(robust, 0.005) << "with the loss the map holds";
  EXPECT_LT(worst_error_with_a_wrong_loop(1.0, false), 1e-6) << "and the right loop alone still fits exactly";
}

}  // namespace
}  // namespace fdslam::backend
