#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>

#include <ceres/gradient_checker.h>

#include "fdslam/backend/cost_functions.hpp"
#include "fdslam/backend/pose_block.hpp"
#include "synthetic_ba.hpp"

namespace fdslam::backend {
namespace {

/// Analytic (or autodiff) Jacobians against Ceres' central differences (ceres::GradientChecker), both mapped
/// to the tangent space by the manifolds. Compared entry-wise relative to the largest entry of the block:
/// the checker's own per-entry relative test fails on entries that are 0 analytically and 1e-12 numerically.
void expect_jacobians_match(const ceres::CostFunction& cost,
                            const std::vector<const ceres::Manifold*>& manifolds,
                            const std::vector<const double*>& params) {
  ceres::NumericDiffOptions options;  // the checker uses Ridders' method; its default first step (1e-2 of
  options.ridders_relative_initial_step_size = 1e-4;  // the value) leaves 1e-2 errors at large rotations
  const ceres::GradientChecker checker(&cost, &manifolds, options);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(params.data(), 1e-6, &results);
  ASSERT_TRUE(results.return_value);
  ASSERT_EQ(results.local_jacobians.size(), params.size());
  for (std::size_t b = 0; b < params.size(); ++b) {
    const ceres::Matrix& J = results.local_jacobians[b];
    const ceres::Matrix& N = results.local_numeric_jacobians[b];
    const double scale = std::max(1.0, J.cwiseAbs().maxCoeff());
    EXPECT_LT((J - N).cwiseAbs().maxCoeff() / scale, 1e-7) << "block " << b << "\n" << results.error_log;
    EXPECT_GT(J.cwiseAbs().maxCoeff(), 0.0) << "block " << b << " is all zero";
  }
}

/// A random keyframe and a point 1-4 m in front of it.
struct RandomView {
  PoseBlock pose;
  Vec3 point;
  Vec2 pixel;
  double depth;
};
RandomView random_view(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Pose T_world_kf = testing::perturb(Pose::Identity(), 1.0, 180.0 * std::abs(u(rng)), rng);
  const Vec3 p_c(u(rng), 0.7 * u(rng), 2.5 + 1.5 * u(rng));
  return {to_block(T_world_kf), T_world_kf * p_c, Vec2(300.0 + 50.0 * u(rng), 200.0 + 50.0 * u(rng)),
          p_c.z() + 0.05 * u(rng)};
}

TEST(CostFunctions, ReprojectionJacobiansMatchNumericDifferentiation) {
  std::mt19937 rng(3);
  const auto manifold = make_pose_manifold();
  const PinholeCamera camera;
  for (int trial = 0; trial < 20; ++trial) {
    const RandomView v = random_view(rng);
    const MonoReprojectionCost mono(camera, v.pixel, 1.44, 0.0, 1.0);
    const RgbdReprojectionCost rgbd(camera, v.pixel, 1.2, v.depth, 0.02);
    expect_jacobians_match(mono, {manifold.get(), nullptr}, {v.pose.data(), v.point.data()});
    expect_jacobians_match(rgbd, {manifold.get(), nullptr}, {v.pose.data(), v.point.data()});
  }
}

TEST(CostFunctions, RelativePoseJacobiansMatchNumericDifferentiation) {
  std::mt19937 rng(4);
  const auto manifold = make_pose_manifold();
  for (int trial = 0; trial < 20; ++trial) {
    const Pose T_a = testing::perturb(Pose::Identity(), 2.0, 170.0, rng);
    const Pose T_b = testing::perturb(T_a, 0.1, 5.0, rng);
    const RelativePoseConstraint c{0, 1, testing::perturb(T_a.inverse() * T_b, 0.01, 1.0, rng), 0.02, 0.01};
    const std::unique_ptr<ceres::CostFunction> cost(make_relative_pose_cost(c));
    const PoseBlock a = to_block(T_a), b = to_block(T_b);
    expect_jacobians_match(*cost, {manifold.get(), manifold.get()}, {a.data(), b.data()});
  }
}

TEST(CostFunctions, RelativePoseResidualIsZeroAtTheMeasurementAndWhitened) {
  std::mt19937 rng(5);
  const Pose T_a = testing::perturb(Pose::Identity(), 1.0, 60.0, rng);
  const Pose T_ab = testing::perturb(Pose::Identity(), 0.2, 10.0, rng);
  RelativePoseConstraint c{0, 1, T_ab, 0.02, 0.01};
  const std::unique_ptr<ceres::CostFunction> cost(make_relative_pose_cost(c));
  const PoseBlock a = to_block(T_a), b = to_block(T_a * T_ab);
  const double* params[2] = {a.data(), b.data()};
  Eigen::Matrix<double, 6, 1> r;
  ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);
  // Moving `to` by 1 cm along x of frame `from`: residual 0.01 / 0.02 = 0.5 in x.
  Pose shift = Pose::Identity();
  shift.translation() = Vec3(0.01, 0.0, 0.0);
  const PoseBlock b2 = to_block(T_a * shift * T_ab);
  params[1] = b2.data();
  ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
  EXPECT_NEAR(r.head<3>().norm(), 0.5, 1e-9);
}

TEST(CostFunctions, ReprojectionResidualIsWhitenedAndFailsBehindTheCamera) {
  const PinholeCamera camera;
  const PoseBlock identity = to_block(Pose::Identity());
  const Vec3 p(0.1, -0.2, 2.0);
  const Vec2 uv = camera.project(p) + Vec2(1.2, 0.0);
  const RgbdReprojectionCost cost(camera, uv, 1.2, 2.1, 0.05);
  const double* params[2] = {identity.data(), p.data()};
  double r[3];
  ASSERT_TRUE(cost.Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[0], -1.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  EXPECT_NEAR(r[2], -2.0, 1e-12);
  const Vec3 behind(0.1, 0.0, -1.0);
  params[1] = behind.data();
  EXPECT_FALSE(cost.Evaluate(params, r, nullptr));
}

TEST(PoseBlock, RoundTripsAndStoresTheInverse) {
  std::mt19937 rng(6);
  const Pose T = testing::perturb(Pose::Identity(), 3.0, 120.0, rng);
  EXPECT_TRUE(from_block(to_block(T)).isApprox(T, 1e-12));
  const PoseBlock b = to_block(T);
  const Vec3 p_w(1.0, 2.0, 3.0);
  const Vec3 p_k = Quat(b[3], b[0], b[1], b[2]) * p_w + Vec3(b[4], b[5], b[6]);
  EXPECT_TRUE(p_k.isApprox(T.inverse() * p_w, 1e-12));
}

}  // namespace
}  // namespace fdslam::backend
