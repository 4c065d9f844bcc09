#include <gtest/gtest.h>

#include <random>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/registration/ransac.hpp"

namespace fdslam::registration {
namespace {

Pose random_pose(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Pose T = Pose::Identity();
  T.linear() = so3_exp(Vec3(n(rng), n(rng), n(rng)));
  T.translation() = Vec3(n(rng), n(rng), n(rng));
  return T;
}

/// `inliers` pairs related by T_a_b (with Gaussian noise sigma on p_a) followed by `outliers` random pairs.
Correspondences problem(const Pose& T_a_b, int inliers, int outliers, double sigma, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::normal_distribution<double> noise(0.0, sigma);
  Correspondences c;
  for (int i = 0; i < inliers; ++i) {
    const Vec3 b(u(rng), u(rng), u(rng));
    c.add(T_a_b * b + Vec3(noise(rng), noise(rng), noise(rng)), b);
  }
  for (int i = 0; i < outliers; ++i) c.add(Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)));
  return c;
}

TEST(Ransac, ExactCorrespondencesGiveTheMotionTo1e8) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose T = random_pose(rng);
    const RigidEstimate e = estimate_rigid_ransac(problem(T, 30, 0, 0.0, rng));
    ASSERT_TRUE(e.found);
    EXPECT_LT((e.T_a_b.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_EQ(e.inliers.size(), 30u);
  }
}

TEST(Ransac, FindsTheInliersAmongMostlyOutliers) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Pose T = random_pose(rng);
    const Correspondences c = problem(T, 40, 160, 0.005, rng);  // 20 % inliers
    const RigidEstimate e = estimate_rigid_ransac(c);
    ASSERT_TRUE(e.found);
    const Pose d = e.T_a_b.inverse() * T;
    EXPECT_LT(d.translation().norm(), 0.01);
    EXPECT_LT(rotation_angle(d.linear()), 0.005);
    std::size_t true_inliers = 0;
    for (std::size_t i : e.inliers) true_inliers += i < 40 ? 1 : 0;
    EXPECT_GE(true_inliers, 39u);
    EXPECT_LE(e.inliers.size() - true_inliers, 2u) << "random pairs rarely fall within 5 cm";
  }
}

TEST(Ransac, IsRepeatableForASeedAndNeedsEnoughInliers) {
  std::mt19937_64 rng(3);
  const Correspondences c = problem(random_pose(rng), 20, 80, 0.01, rng);
  const RigidEstimate a = estimate_rigid_ransac(c), b = estimate_rigid_ransac(c);
  EXPECT_EQ(a.T_a_b.matrix(), b.T_a_b.matrix());
  EXPECT_EQ(a.inliers, b.inliers);
  RansacConfig strict;
  strict.min_inliers = 50;
  EXPECT_FALSE(estimate_rigid_ransac(c, strict).found);
  Correspondences two;
  two.add(Vec3::Zero(), Vec3::Zero());
  two.add(Vec3::UnitX(), Vec3::UnitX());
  EXPECT_FALSE(estimate_rigid_ransac(two).found);
}

TEST(Ransac, OnlyOutliersFindNothing) {
  std::mt19937_64 rng(5);
  RansacConfig config;
  config.min_inliers = 8;
  EXPECT_FALSE(estimate_rigid_ransac(problem(Pose::Identity(), 0, 300, 0.0, rng), config).found);
}

TEST(Ransac, RejectsBadConfigs) {
  RansacConfig c;
  c.inlier_threshold = 0.0;
  EXPECT_THROW(c.validate("r"), InputError);
  c = RansacConfig{};
  c.confidence = 1.0;
  EXPECT_THROW(c.validate("r"), InputError);
  c = RansacConfig{};
  c.min_inliers = 2;
  EXPECT_THROW(c.validate("r"), InputError);
}

}  // namespace
}  // namespace fdslam::registration
