// pipeline/feature_guess: the ORB + RANSAC pose of two synthetic views against their exact relative pose.
#include <gtest/gtest.h>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/pipeline/feature_guess.hpp"
#include "fdslam/registration/orb_method.hpp"
#include "fdslam/sim/render.hpp"
#include "fdslam/sim/scene.hpp"
#include "fdslam/sim/synth_config.hpp"
#include "fdslam/sim/trajectory.hpp"

namespace fdslam::pipeline {
namespace {

registration::Keypoints3d orb_of(const sim::Scene& scene, const PinholeCamera& camera,
                                 const Pose& T_world_camera) {
  const RgbdFrame f = sim::render_frame(scene, camera, T_world_camera, false, 1, {});
  return registration::OrbMethod().describe({f.colour, f.depth, camera});
}

TEST(FeatureGuess, RecoversTheRelativePoseOfTwoViews) {
  sim::SynthConfig config;
  config.width = 320;
  config.height = 240;
  const sim::Scene scene = sim::make_default_scene(1);
  const std::vector<Pose> poses = sim::trajectory(config);
  const PinholeCamera camera = config.camera();
  const Pose T_a = poses[0], T_b = poses[12];  // ~20 cm and several degrees apart
  std::size_t inliers = 0;
  const auto T_a_b = feature_guess(orb_of(scene, camera, T_a), orb_of(scene, camera, T_b), {}, &inliers);
  ASSERT_TRUE(T_a_b.has_value());
  const Pose error = (T_a.inverse() * T_b).inverse() * *T_a_b;
  EXPECT_LT(error.translation().norm(), 0.01);
  EXPECT_LT(rotation_angle(error.linear()), 0.01);
  EXPECT_GE(inliers, 20u);
  EXPECT_TRUE(within(error, 0.01, 0.6));
  // Views of the scene from opposite sides of the loop share nothing.
  EXPECT_FALSE(feature_guess(orb_of(scene, camera, T_a), orb_of(scene, camera, poses[300]), {}).has_value());
}

TEST(FeatureGuess, BadConfigIsNamed) {
  FeatureGuessConfig c;
  c.min_inliers = 2;
  EXPECT_THROW(c.validate(), InputError);
  c = {};
  c.agree_rotation_deg = 0.0;
  EXPECT_THROW(c.validate(), InputError);
}

}  // namespace
}  // namespace fdslam::pipeline
