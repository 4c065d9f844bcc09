#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/eval/trajectory_error.hpp"
#include "test_data.hpp"

namespace fdslam::eval {
namespace {

std::vector<io::StampedPose> random_walk(std::size_t n, double dt, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> step(0.0, 0.01), turn(0.0, 0.01);
  std::vector<io::StampedPose> out;
  Pose T = Pose::Identity();
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back({1.0 + dt * static_cast<double>(i), T});
    Pose delta = Pose::Identity();
    delta.linear() = so3_exp(Vec3(turn(rng), turn(rng), turn(rng)));
    delta.translation() = Vec3(step(rng) + 0.01, step(rng), step(rng));
    T = T * delta;
  }
  return out;
}

std::vector<io::StampedPose> transformed(const std::vector<io::StampedPose>& in, const Pose& T_a_b,
                                         double scale) {
  auto out = in;
  for (auto& p : out) {
    p.T_world_camera.translation() *= scale;
    p.T_world_camera = T_a_b * p.T_world_camera;
  }
  return out;
}

Pose some_transform() {
  Pose T = Pose::Identity();
  T.linear() = so3_exp(Vec3(0.3, -0.2, 1.1));
  T.translation() = Vec3(2.0, -1.0, 0.5);
  return T;
}

TEST(Stats, MatchesNumpyDefinitions) {
  const auto s = compute_stats({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);  // numpy averages the two middle values
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population std
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(median({5.0, 1.0, 3.0}), 3.0);
}

TEST(Ate, RigidlyMovedCopyHasZeroError) {
  const auto gt = random_walk(200, 0.033, 1);
  const auto result = evaluate_ate(gt, transformed(gt, some_transform(), 1.0));
  EXPECT_EQ(result.translation.count, 200u);
  EXPECT_LT(result.translation.rmse, 1e-9);
  // The alignment recovers the inverse of the applied transform.
  const Pose T = some_transform().inverse();
  EXPECT_LT((result.T_groundtruth_estimate.R - T.linear()).norm(), 1e-9);
  EXPECT_LT((result.T_groundtruth_estimate.t - T.translation()).norm(), 1e-9);
}

TEST(Ate, ScaleOnlyRemovedWhenAsked) {
  const auto gt = random_walk(100, 0.033, 2);
  const auto est = transformed(gt, some_transform(), 0.5);
  EXPECT_GT(evaluate_ate(gt, est).translation.rmse, 1e-3);
  AteConfig sim3;
  sim3.estimate_scale = true;
  const auto r = evaluate_ate(gt, est, sim3);
  EXPECT_LT(r.translation.rmse, 1e-9);
  EXPECT_NEAR(r.T_groundtruth_estimate.scale, 2.0, 1e-9);
  AteConfig fixed;
  fixed.scale = 2.0;  // TUM's --scale: a known factor
  EXPECT_LT(evaluate_ate(gt, est, fixed).translation.rmse, 1e-9);
}

TEST(Ate, KnownOffsetGivesKnownError) {
  // Offsets of +/- 1 cm along x in the sign pattern + - - + per block of 4 poses, on a trajectory in the
  // plane x = 0 whose z is constant per block: the offsets are uncorrelated with the positions and have zero
  // mean, so the optimal alignment is the identity and every error is exactly 1 cm.
  std::vector<io::StampedPose> gt, est;
  for (int i = 0; i < 100; ++i) {
    Pose T = Pose::Identity();
    T.translation() = Vec3(0.0, 0.1 * i, 0.02 * ((i / 4) % 7));
    gt.push_back({i * 0.1, T});
    T.translation().x() += (i % 4 == 0 || i % 4 == 3) ? 0.01 : -0.01;
    est.push_back({i * 0.1 + 0.005, T});
  }
  const auto r = evaluate_ate(gt, est);
  EXPECT_NEAR(r.translation.rmse, 0.01, 1e-9);
  EXPECT_NEAR(r.translation.min, 0.01, 1e-9);
}

TEST(Ate, UnmatchedTimestampsAreAnError) {
  const auto gt = random_walk(50, 0.033, 3);
  auto est = gt;
  for (auto& p : est) p.timestamp += 100.0;
  EXPECT_THROW(evaluate_ate(gt, est), InputError);
}

TEST(Rpe, PerfectEstimateHasZeroErrorAndKnownPairCount) {
  const auto gt = random_walk(100, 0.1, 4);
  RpeConfig frames;
  frames.delta = 5;
  frames.unit = DeltaUnit::Frames;
  const auto r = evaluate_rpe(gt, transformed(gt, some_transform(), 1.0), frames);
  // pairs (i, i+5) for i + 5 < 99 (a pair ending on the last pose is dropped as in evaluate_rpe.py),
  // and i >= 95 clamps to the last index.
  EXPECT_EQ(r.translation.count, 94u);
  EXPECT_LT(r.translation.max, 1e-9);
  EXPECT_LT(r.rotation.max, 1e-7);
}

TEST(Rpe, ConstantRelativeErrorIsMeasured) {
  // The estimate's every step is the true step followed by a 1 degree yaw about the camera z axis.
  std::vector<io::StampedPose> gt, est;
  Pose G = Pose::Identity(), E = Pose::Identity();
  Pose step = Pose::Identity();
  step.translation() = Vec3(0.0, 0.0, 0.05);
  Pose yaw = Pose::Identity();
  yaw.linear() = so3_exp(Vec3(0.0, 0.0, M_PI / 180.0));
  for (int i = 0; i < 50; ++i) {
    gt.push_back({i * 1.0, G});
    est.push_back({i * 1.0, E});
    G = G * step;
    E = E * step * yaw;
  }
  RpeConfig one;
  one.delta = 1;
  one.unit = DeltaUnit::Frames;
  const auto r = evaluate_rpe(gt, est, one);
  EXPECT_NEAR(r.rotation.mean, M_PI / 180.0, 1e-9);
  EXPECT_NEAR(r.rotation.std, 0.0, 1e-9);
}

// An estimate that never moves spans 0 m: no pair is 1 m of path apart, which is an error, not the
// bisection's pairing of every pose with the first one. Seconds give the same error when too short.
TEST(Rpe, NoPairSpansTheDeltaIsAnError) {
  const auto gt = random_walk(50, 0.1, 7);
  std::vector<io::StampedPose> still = gt;
  for (auto& p : still) p.T_world_camera = Pose::Identity();
  RpeConfig per_metre;
  per_metre.delta = 1.0;
  per_metre.unit = DeltaUnit::Metres;
  try {
    evaluate_rpe(gt, still, per_metre);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("RPE: the estimate spans 0 m, less than the delta of 1 m"),
              std::string::npos)
        << e.what();
  }
  RpeConfig long_delta;
  long_delta.delta = 10.0;  // s; the walk lasts 4.9 s
  EXPECT_THROW(evaluate_rpe(gt, gt, long_delta), InputError);
}

TEST(Rpe, DeltaUnitParsing) {
  EXPECT_EQ(parse_delta_unit("s"), DeltaUnit::Seconds);
  EXPECT_EQ(parse_delta_unit("f"), DeltaUnit::Frames);
  EXPECT_EQ(parse_delta_unit("m"), DeltaUnit::Metres);
  EXPECT_THROW(parse_delta_unit("deg"), InputError);
}

// Acceptance: the official TUM scripts' figures on fr1/xyz
// (../shared/data/tum_fr1_xyz_trajectories/SOURCE.txt).
TEST(TumBenchmark, Fr1XyzAteMatchesOfficialScript) {
  FDSLAM_REQUIRE_DATA(dir, "tum_fr1_xyz_trajectories");
  const auto gt = io::read_tum_trajectory((dir / "groundtruth.txt").string());
  const auto est = io::read_tum_trajectory((dir / "rgbdslam_estimate.txt").string());
  const auto r = evaluate_ate(gt, est);
  EXPECT_EQ(r.translation.count, 786u);
  EXPECT_NEAR(r.translation.rmse, 0.013473, 1e-6);
  EXPECT_NEAR(r.translation.mean, 0.012029, 1e-6);
  EXPECT_NEAR(r.translation.median, 0.011176, 1e-6);
  EXPECT_NEAR(r.translation.std, 0.006068, 1e-6);
  EXPECT_NEAR(r.translation.min, 0.000939, 1e-6);
  EXPECT_NEAR(r.translation.max, 0.034727, 1e-6);
}

TEST(TumBenchmark, Fr1XyzRpeMatchesOfficialScript) {
  FDSLAM_REQUIRE_DATA(dir, "tum_fr1_xyz_trajectories");
  const auto gt = io::read_tum_trajectory((dir / "groundtruth.txt").string());
  const auto est = io::read_tum_trajectory((dir / "rgbdslam_estimate.txt").string());
  const auto r = evaluate_rpe(gt, est);  // delta 1 s
  EXPECT_EQ(r.translation.count, 753u);
  EXPECT_NEAR(r.translation.rmse, 0.021217, 1e-6);
  EXPECT_NEAR(r.translation.mean, 0.019524, 1e-6);
  EXPECT_NEAR(r.translation.median, 0.019309, 1e-6);
  EXPECT_NEAR(r.translation.max, 0.048152, 1e-6);
  const double deg = 180.0 / M_PI;
  EXPECT_NEAR(r.rotation.rmse * deg, 0.934480, 1e-6);
  EXPECT_NEAR(r.rotation.mean * deg, 0.841472, 1e-6);
  EXPECT_NEAR(r.rotation.max * deg, 2.295985, 1e-6);
}

}  // namespace
}  // namespace fdslam::eval
