#include <gtest/gtest.h>

#include <cmath>

#include "fdslam/core/se3.hpp"
#include "fdslam/eval/run_evaluation.hpp"

namespace fdslam::eval {
namespace {

/// A helix (not a line: the ATE's alignment needs its rotation fixed), `scale` m in radius, stamped 0.1 s
/// apart.
std::vector<io::StampedPose> helix(std::size_t n, double scale) {
  std::vector<io::StampedPose> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 0.3 * double(i);
    Pose T = Pose::Identity();
    T.linear() = so3_exp(Vec3(0.0, 0.0, a));
    T.translation() = scale * Vec3(std::cos(a), std::sin(a), 0.05 * double(i));
    out.push_back({0.1 * double(i), T});
  }
  return out;
}

/// One triangle with its corners at a, b, c.
TriangleMesh triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  TriangleMesh mesh;
  mesh.vertices = {a.cast<float>(), b.cast<float>(), c.cast<float>()};
  mesh.triangles = {{0, 1, 2}};
  return mesh;
}

TEST(RunEvaluation, AFewPosesGiveNoFiguresAndSayWhy) {
  const auto gt = helix(10, 1.0);
  const RunEvaluation e = evaluate_run(gt, {gt[0], gt[1]}, {}, nullptr);
  EXPECT_FALSE(e.ate);
  EXPECT_FALSE(e.rpe);
  EXPECT_EQ(e.ate_not_computed, "only 2 frames have a pose (need 3)");
  // Stamps that match no ground-truth pose: evaluate_ate's reason.
  auto shifted = gt;
  for (auto& p : shifted) p.timestamp += 100.0;
  const RunEvaluation f = evaluate_run(gt, shifted, {}, nullptr);
  EXPECT_FALSE(f.ate);
  EXPECT_FALSE(f.ate_not_computed.empty());
}

TEST(RunEvaluation, AnExactTrajectoryHasZeroErrorAndDriftOnlyOverAMetre) {
  const auto gt = helix(20, 1.0);  // 5.7 m of path
  const RunEvaluation e = evaluate_run(gt, gt, {}, nullptr);
  ASSERT_TRUE(e.ate && e.rpe && e.drift_per_metre);
  EXPECT_NEAR(e.ate->translation.rmse, 0.0, 1e-9);
  EXPECT_NEAR(e.drift_per_metre->translation.rmse, 0.0, 1e-9);
  EXPECT_FALSE(e.reconstruction) << "no mesh, no reconstruction error";
  const auto short_path = helix(5, 0.05);  // 6 cm: no pair 1 m apart
  const RunEvaluation s = evaluate_run(short_path, short_path, {}, nullptr);
  ASSERT_TRUE(s.ate);
  EXPECT_FALSE(s.drift_per_metre);
}

TEST(RunEvaluation, TheMeshIsComparedInTheGroundTruthsFrame) {
  // The estimate is the ground truth moved by T (its whole frame): the ATE's alignment undoes T, and a mesh
  // in the estimate's frame then lies on the ground-truth mesh.
  Pose T = Pose::Identity();
  T.linear() = so3_exp(Vec3(0.0, 0.0, 0.5));
  T.translation() = Vec3(1.0, -2.0, 0.5);
  const auto gt = helix(20, 1.0);
  auto estimate = gt;
  for (auto& p : estimate) p.T_world_camera = T * p.T_world_camera;
  const TriangleMesh gt_mesh = triangle(Vec3(0, 0, 2), Vec3(1, 0, 2), Vec3(0, 1, 2));
  const TriangleMesh mesh =
      triangle(T * Vec3(0, 0, 2), T * Vec3(1, 0, 2), T * Vec3(0, 1, 2));  // the same surface, moved by T
  RunEvaluationConfig config;
  config.recon.samples = 2000;
  const RunEvaluation e = evaluate_run(gt, estimate, mesh, &gt_mesh, config);
  ASSERT_TRUE(e.reconstruction);
  EXPECT_LT(e.reconstruction->accuracy.mean, 1e-4);
  EXPECT_GT(e.reconstruction->completeness, 0.99);
  // Without the alignment the moved mesh would be metres away.
  const RunEvaluation unmoved = evaluate_run(gt, gt, mesh, &gt_mesh, config);
  ASSERT_TRUE(unmoved.reconstruction);
  EXPECT_GT(unmoved.reconstruction->accuracy.mean, 0.5);
}

TEST(MatchCheck, AnEstimateIsWrongBeyondEitherBound) {
  Pose T_world_a = Pose::Identity(), T_world_b = Pose::Identity();
  T_world_a.translation() = Vec3(1, 2, 3);
  T_world_b.linear() = so3_exp(Vec3(0.1, 0.2, 0.3));
  T_world_b.translation() = Vec3(0, 1, 0);
  const Pose truth = T_world_a.inverse() * T_world_b;
  const MatchError exact = check_match(T_world_a, T_world_b, truth);
  EXPECT_NEAR(exact.translation, 0.0, 1e-12);
  EXPECT_NEAR(exact.rotation_deg, 0.0, 1e-5);  // an angle from acos: ~sqrt(eps) near 0
  EXPECT_FALSE(exact.wrong);

  Pose off = truth;
  off.translation() += truth.linear() * Vec3(0.09, 0, 0);  // 9 cm in the source frame
  EXPECT_NEAR(check_match(T_world_a, T_world_b, off).translation, 0.09, 1e-12);
  EXPECT_FALSE(check_match(T_world_a, T_world_b, off).wrong);
  off.translation() += truth.linear() * Vec3(0.02, 0, 0);  // 11 cm
  EXPECT_TRUE(check_match(T_world_a, T_world_b, off).wrong);

  Pose turned = truth;
  turned.linear() = truth.linear() * so3_exp(Vec3(0, 0, 6.0 * M_PI / 180.0));
  const MatchError t = check_match(T_world_a, T_world_b, turned);
  EXPECT_NEAR(t.rotation_deg, 6.0, 1e-9);
  EXPECT_TRUE(t.wrong);
  MatchCheckConfig loose;
  loose.max_rotation_deg = 7.0;
  EXPECT_FALSE(check_match(T_world_a, T_world_b, turned, loose).wrong);
}

}  // namespace
}  // namespace fdslam::eval
