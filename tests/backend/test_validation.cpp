#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <string>

#include "fdslam/backend/bundle_adjustment.hpp"
#include "fdslam/core/error.hpp"
#include "synthetic_ba.hpp"

namespace fdslam::backend {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

BaProblem small_problem() {
  testing::SyntheticOptions o;
  o.keyframes = 3;
  o.points = 20;
  return testing::make_synthetic(o).problem;
}

/// solve() throws InputError whose message contains `expected`, and leaves the problem unchanged.
void expect_input_error(BaProblem p, const std::string& expected, const BaConfig& config = {}) {
  const std::vector<Pose> before = p.T_world_keyframe;
  try {
    solve(p, config);
    ADD_FAILURE() << "no InputError, expected one containing '" << expected << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
  for (std::size_t k = 0; k < before.size(); ++k)  // bitwise: NaN != NaN
    EXPECT_EQ(std::memcmp(p.T_world_keyframe[k].data(), before[k].data(), sizeof(double) * 16), 0);
}

TEST(Validation, SmallProblemIsValid) {
  EXPECT_NO_THROW(validate(small_problem()));
}

TEST(Validation, ObservationIndexOutOfRange) {
  BaProblem p = small_problem();
  p.observations[5].keyframe = 3;
  expect_input_error(p, "observation 5: keyframe index 3 out of range [0, 3)");
  p = small_problem();
  p.observations[2].point = -1;
  expect_input_error(p, "observation 2: point index -1 out of range [0, 20)");
}

TEST(Validation, NonFiniteValues) {
  BaProblem p = small_problem();
  p.T_world_keyframe[1].translation().x() = kNaN;
  expect_input_error(p, "T_world_keyframe[1] is not finite");
  p = small_problem();
  p.p_world[7].y() = kNaN;
  expect_input_error(p, "p_world[7] is not finite");
  p = small_problem();
  p.observations[0].pixel.x() = kNaN;
  expect_input_error(p, "observation 0: pixel is not finite");
  p = small_problem();
  p.observations[1].depth = kNaN;
  expect_input_error(p, "observation 1: depth is not finite");
}

TEST(Validation, SizeMismatches) {
  BaProblem p = small_problem();
  p.keyframe_fixed.pop_back();
  expect_input_error(p, "keyframe_fixed has 2 entries, T_world_keyframe 3");
  p = small_problem();
  p.point_fixed.assign(5, false);
  expect_input_error(p, "point_fixed has 5 entries, p_world 20");
}

TEST(Validation, GaugeRotationSigmasCameraAndRelativePoses) {
  BaProblem p = small_problem();
  p.keyframe_fixed.assign(3, false);
  expect_input_error(p, "no keyframe is fixed");
  p = small_problem();
  p.T_world_keyframe[2].linear() *= 1.1;
  expect_input_error(p, "T_world_keyframe[2] has a rotation that is not orthonormal");
  p = small_problem();
  p.observations[3].sigma_px = 0.0;
  expect_input_error(p, "observation 3: sigma_px");
  p = small_problem();
  p.camera.fx = -1.0;
  expect_input_error(p, "bundle adjustment camera");
  p = small_problem();
  p.relative_poses.push_back({0, 4, Pose::Identity(), 0.01, 0.01});
  expect_input_error(p, "relative pose 0: to index 4 out of range [0, 3)");
  p = small_problem();
  p.relative_poses.push_back({1, 1, Pose::Identity(), 0.01, 0.01});
  expect_input_error(p, "relative pose 0: from and to are the same keyframe 1");
  p = small_problem();
  p.relative_poses.push_back({0, 1, Pose::Identity(), 0.0, 0.01});
  expect_input_error(p, "relative pose 0: sigmas");
}

TEST(Validation, BadConfig) {
  BaConfig c;
  c.num_threads = 0;
  expect_input_error(small_problem(), "num_threads", c);
  c = {};
  c.depth_sigma_factor = -1.0;
  expect_input_error(small_problem(), "depth_sigma_factor", c);
}

}  // namespace
}  // namespace fdslam::backend
