#include <gtest/gtest.h>

#include <iostream>

#include "fdslam/backend/bundle_adjustment.hpp"
#include "synthetic_ba.hpp"

namespace fdslam::backend {
namespace {

using testing::accuracy;
using testing::make_synthetic;
using testing::SyntheticOptions;

/// Outlier detection quality against the generator's truth.
struct Detection {
  double precision = 1.0, recall = 1.0;
};
Detection detection(const std::vector<bool>& truth, const std::vector<bool>& inlier) {
  int flagged = 0, hit = 0, outliers = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    flagged += inlier[i] ? 0 : 1;
    outliers += truth[i] ? 1 : 0;
    hit += truth[i] && !inlier[i] ? 1 : 0;
  }
  return {flagged > 0 ? double(hit) / flagged : 1.0, outliers > 0 ? double(hit) / outliers : 1.0};
}

TEST(BundleAdjustment, RecoversNoisySyntheticSceneWithOutliers) {
  testing::SyntheticBa s = make_synthetic();
  const Pose T0 = s.problem.T_world_keyframe[0];
  const BaSummary summary = solve(s.problem);
  ASSERT_TRUE(summary.usable) << summary.report;
  const testing::Accuracy a = accuracy(s);
  const Detection d = detection(s.is_outlier, summary.observation_inlier);
  std::cout << "observations " << s.problem.observations.size() << ", worst pose "
            << a.worst_pose.translation * 1e3 << " mm / " << a.worst_pose.rotation_deg
            << " deg, median point " << a.median_point * 1e3 << " mm, outliers " << summary.outliers
            << " precision " << d.precision << " recall " << d.recall << ", " << summary.iterations
            << " iterations, " << summary.solve_ms << " ms\n";
  // Measured (seed 1): 2.3 mm / 0.060 deg, median point 2.1 mm, precision 0.99, recall 1; seeds 1-12 stay
  // within 2.7 mm / 0.061 deg / 2.16 mm. The start is 30 mm / 2 deg / 30 mm off.
  EXPECT_LT(a.worst_pose.translation, 3.5e-3);
  EXPECT_LT(a.worst_pose.rotation_deg, 0.08);
  EXPECT_LT(a.median_point, 2.6e-3);
  EXPECT_GT(d.precision, 0.95);
  EXPECT_GT(d.recall, 0.98);
  EXPECT_TRUE(s.problem.T_world_keyframe[0].isApprox(T0, 0.0)) << "the fixed keyframe moved";
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  EXPECT_EQ(summary.observation_inlier.size(), s.problem.observations.size());
  // The generator's pixel noise is 0.5 sigma_px: the inliers' whitened reprojection RMS must say so (a
  // little less, for the degrees of freedom the solve absorbs).
  std::cout << "whitened rms: pixel " << summary.rms_pixel_whitened << ", depth "
            << summary.rms_depth_whitened << "\n";
  EXPECT_GT(summary.rms_pixel_whitened, 0.35);
  EXPECT_LT(summary.rms_pixel_whitened, 0.55);
  EXPECT_GT(summary.rms_depth_whitened, 0.0);
}

TEST(BundleAdjustment, NoiseFreeProblemIsSolvedExactly) {
  SyntheticOptions o;
  o.pixel_noise = o.depth_noise = o.outlier_fraction = 0.0;
  testing::SyntheticBa s = make_synthetic(o);
  const BaSummary summary = solve(s.problem);
  ASSERT_TRUE(summary.usable) << summary.report;
  const testing::Accuracy a = accuracy(s);
  EXPECT_LT(a.worst_pose.translation, 1e-6);  // Ceres' default tolerances; the start is 30 mm / 2 deg off
  EXPECT_LT(a.worst_pose.rotation_deg, 1e-5);
  EXPECT_LT(a.median_point, 1e-6);
  EXPECT_EQ(summary.outliers, 0);
  EXPECT_LT(summary.rms_pixel_whitened, 1e-4);
  EXPECT_LT(summary.rms_depth_whitened, 1e-4);
}

TEST(BundleAdjustment, MonoOnlyWithTwoFixedKeyframesConverges) {
  SyntheticOptions o;
  o.rgbd_fraction = 0.0;  // scale comes from the two fixed keyframes
  testing::SyntheticBa s = make_synthetic(o);
  s.problem.T_world_keyframe[1] = s.T_world_keyframe_true[1];
  s.problem.keyframe_fixed[1] = true;
  const BaSummary summary = solve(s.problem);
  ASSERT_TRUE(summary.usable) << summary.report;
  const testing::Accuracy a = accuracy(s);
  EXPECT_LT(a.worst_pose.translation, 3e-3);
  EXPECT_LT(a.worst_pose.rotation_deg, 0.05);
  EXPECT_LT(a.median_point, 3e-3);
}

TEST(BundleAdjustment, FixedPointsStayAndUnderdeterminedPointsAreLeftAlone) {
  testing::SyntheticBa s = make_synthetic();
  s.problem.point_fixed.assign(s.problem.p_world.size(), false);
  s.problem.point_fixed[3] = true;
  const Vec3 fixed = s.problem.p_world[3];
  // A point seen once, without depth: its position along the ray is free, so it must not be optimised.
  const Vec3 lonely(0.2, 0.1, 0.0);
  s.problem.p_world.push_back(lonely);
  s.problem.point_fixed.push_back(false);
  const Vec3 p_c = s.T_world_keyframe_true[2].inverse() * lonely;
  s.problem.observations.push_back(
      {2, int(s.problem.p_world.size()) - 1, s.problem.camera.project(p_c), 0.0, 1.0});
  // A point that is never observed.
  s.problem.p_world.push_back(Vec3(5.0, 5.0, 5.0));
  s.problem.point_fixed.push_back(false);
  const BaSummary summary = solve(s.problem);
  ASSERT_TRUE(summary.usable) << summary.report;
  EXPECT_EQ(s.problem.p_world[3], fixed);
  EXPECT_EQ(s.problem.p_world[s.problem.p_world.size() - 2], lonely);
  EXPECT_EQ(s.problem.p_world.back(), Vec3(5.0, 5.0, 5.0));
  EXPECT_GE(summary.unconstrained_points, 2);
}

TEST(BundleAdjustment, PointBehindTheCameraIsAnOutlierNotAFailure) {
  testing::SyntheticBa s = make_synthetic();
  const int k = 4;
  const Pose& T = s.T_world_keyframe_true[k];
  s.problem.p_world.push_back(T * Vec3(0.0, 0.0, -1.0));  // 1 m behind keyframe 4
  s.problem.observations.push_back({k, int(s.problem.p_world.size()) - 1, Vec2(320.0, 240.0), 0.0, 1.0});
  const BaSummary summary = solve(s.problem);
  ASSERT_TRUE(summary.usable) << summary.report;
  EXPECT_FALSE(summary.observation_inlier.back());
}

TEST(BundleAdjustment, EmptyProblemIsUsable) {
  BaProblem p;
  const BaSummary summary = solve(p);
  EXPECT_TRUE(summary.usable);
  EXPECT_EQ(summary.outliers, 0);
}

TEST(BundleAdjustment, PreCancelledSolveLeavesTheProblemUnchanged) {
  testing::SyntheticBa s = make_synthetic();
  const std::vector<Pose> before = s.problem.T_world_keyframe;
  const std::atomic<bool> cancel{true};
  const BaSummary summary = solve(s.problem, {}, &cancel);
  EXPECT_TRUE(summary.cancelled);
  EXPECT_FALSE(summary.usable);
  for (std::size_t k = 0; k < before.size(); ++k)
    EXPECT_TRUE(s.problem.T_world_keyframe[k].isApprox(before[k], 0.0));
}

}  // namespace
}  // namespace fdslam::backend
