#include <random>

#include <gtest/gtest.h>

#include "fdslam/features/pose_refinement.hpp"
#include "features_test_util.hpp"

namespace fdslam::features {
namespace {

using testing::make_pose;
using testing::pose_error;

struct Problem {
  std::vector<Correspondence> correspondences;
  std::vector<bool> is_outlier;
};

/// Points 1-4 m in front of T_world_camera, seen with 0.5 px noise; `outlier_fraction` get a random pixel.
Problem make_problem(const PinholeCamera& cam, const Pose& T_world_camera, int n, double outlier_fraction,
                     unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uu(0, cam.width - 1), vv(0, cam.height - 1), zz(1.0, 4.0),
      unit(0, 1);
  std::normal_distribution<double> noise(0.0, 0.5);
  Problem p;
  for (int i = 0; i < n; ++i) {
    const Vec2 uv(uu(rng), vv(rng));
    const Vec3 p_world = T_world_camera * cam.unproject(uv.x(), uv.y(), zz(rng));
    const bool outlier = unit(rng) < outlier_fraction;
    const Vec2 pixel = outlier ? Vec2(uu(rng), vv(rng)) : Vec2(uv + Vec2(noise(rng), noise(rng)));
    p.correspondences.push_back({p_world, pixel, 1.0});
    p.is_outlier.push_back(outlier);
  }
  return p;
}

TEST(PoseRefinement, RecoversThePoseFromAFiveCentimetreThreeDegreeOffsetWithOutliers) {
  const PinholeCamera cam;
  const Pose T_true = make_pose({0.4, -0.2, 1.0}, {0.2, 1.0, 0.1}, 25.0);
  const Problem p = make_problem(cam, T_true, 300, 0.2, 7);
  const Pose guess = T_true * make_pose({0.03, -0.03, 0.03}, {1.0, -0.5, 0.3}, 3.0);
  const PoseRefinement r = refine_pose(cam, p.correspondences, guess);
  ASSERT_TRUE(r.ok);
  const auto [dt, dr] = pose_error(T_true, r.T_world_camera);
  EXPECT_LT(dt, 0.005);
  EXPECT_LT(dr, 0.1);
  int true_pos = 0, flagged = 0, outliers = 0;
  for (std::size_t i = 0; i < p.is_outlier.size(); ++i) {
    outliers += p.is_outlier[i];
    flagged += !r.inlier[i];
    true_pos += p.is_outlier[i] && !r.inlier[i];
  }
  EXPECT_GE(true_pos, 0.95 * outliers);  // outlier recall
  EXPECT_GE(true_pos, 0.95 * flagged);   // outlier precision
}

TEST(PoseRefinement, ReportsFailureWithTooFewCorrespondences) {
  const PinholeCamera cam;
  const Problem p = make_problem(cam, Pose::Identity(), 8, 0.0, 3);
  const Pose guess = make_pose({0.02, 0, 0}, {0, 1, 0}, 1.0);
  const PoseRefinement r = refine_pose(cam, p.correspondences, guess);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.T_world_camera.isApprox(guess));
}

TEST(PoseRefinement, PointsBehindTheCameraAreOutliers) {
  const PinholeCamera cam;
  Problem p = make_problem(cam, Pose::Identity(), 50, 0.0, 5);
  p.correspondences[0].p_world = Vec3(0.1, 0.1, -1.0);
  const PoseRefinement r = refine_pose(cam, p.correspondences, Pose::Identity());
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.inlier[0]);
  EXPECT_EQ(r.inliers, 49);
}

}  // namespace
}  // namespace fdslam::features
