// The shipped model (models/place_descriptors.pt, see models/README.md) on a room it was not trained on.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/place/descriptor_model.hpp"
#include "fdslam/place/learned_method.hpp"
#include "fdslam/sim/random_scene.hpp"
#include "fdslam/sim/render.hpp"

namespace fdslam::place {
namespace {

sim::SynthConfig room7() {
  sim::SynthConfig config;
  config.scene = sim::SceneKind::Random;
  config.seed = 7;
  config.frames = 300;
  config.width = 320;
  config.height = 240;
  return config;
}

/// Frame `i` of held-out room 7's 300-frame loop (320x240, noise on).
RgbdFrame room_frame(std::size_t i) {
  const sim::SynthConfig config = room7();
  const sim::SceneAndLoop room = sim::make_synth_scene(config);
  const Pose T_world_camera = sim::trajectory(config, room.loop)[i];
  return sim::render_frame(room.scene, config.camera(), T_world_camera, true, i);
}

/// Frame `i` of room 7 fused alone, in its camera's frame.
ColouredCloud room_cloud(std::size_t i) {
  const sim::SynthConfig config = room7();
  const RgbdFrame f = room_frame(i);
  map::TsdfVolume volume;
  volume.integrate(f, config.camera(), Pose::Identity());
  return extract_cloud(volume).cloud;
}

class ShippedModel : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(default_model_path()))
        << default_model_path() << " is missing: the repository ships it (models/README.md)";
  }
};

// The network sees coordinates, so it is not invariant by construction; training rotates clouds about the
// camera's vertical by up to 45 degrees. Measured (docs/records/place/README.md): the global descriptor moves less
// under such a motion than between two places of the same room.
TEST_F(ShippedModel, GlobalDescriptorNearlyKeepsUnderARigidMotion) {
  const DescriptorModel model = DescriptorModel::load(default_model_path());
  const ColouredCloud a = room_cloud(0), b = room_cloud(150);
  ASSERT_GT(a.size(), 1000u);
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.5, Vec3::UnitY()).toRotationMatrix() *
               Eigen::AngleAxisd(0.1, Vec3::UnitX()).toRotationMatrix();
  T.translation() = Vec3(0.5, -0.2, 0.3);
  Pose shift = Pose::Identity();
  shift.translation() = Vec3(2.0, 1.0, -3.0);
  const Eigen::VectorXf ga = model.describe(a).global;
  const float moved = (model.describe(transformed(a, T)).global - ga).norm();
  const float shifted = (model.describe(transformed(a, shift)).global - ga).norm();
  const float other = (model.describe(b).global - ga).norm();
  std::cout << "global descriptor distance: translated " << shifted << ", rotated 0.5 rad and moved " << moved
            << ", another place of the room " << other << "\n";
  EXPECT_LT(shifted, 0.05f);
  EXPECT_LT(moved, 0.5f * other);
}

// The learned method asked for every point gives the cloud's points with the keypoints among them (the same
// descriptor rows), and a view matched with itself against every point pairs each keypoint with itself.
TEST_F(ShippedModel, LearnedMethodGivesEveryPointWithTheKeypointsAmongThem) {
  const DescriptorModel model = DescriptorModel::load(default_model_path());
  const RgbdFrame f = room_frame(0);
  const LearnedMethod method(model, map::TsdfConfig{}, CloudConfig{}, /*every_point=*/true);
  const registration::Keypoints3d k = method.describe({f.colour, f.depth, room7().camera()});
  ASSERT_GT(k.size(), 100u);
  ASSERT_EQ(k.every_point.size(), std::size_t(k.every_descriptor.rows));
  ASSERT_GT(k.every_point.size(), k.size());
  for (std::size_t i = 0; i < k.size(); ++i) {
    const auto at = std::find(k.every_point.begin(), k.every_point.end(), k.points[i]);
    ASSERT_NE(at, k.every_point.end()) << "keypoint " << i << " is not among every point";
    const int row = int(at - k.every_point.begin());
    EXPECT_EQ(cv::norm(k.descriptors.row(int(i)), k.every_descriptor.row(row)), 0.0);
  }
  registration::MatchConfig match;
  match.against_every_point = true;
  const registration::Correspondences c = registration::match_mutual(k, k, match);
  EXPECT_EQ(c.size(), k.size());
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(c.p_a[i], c.p_b[i]);
}

}  // namespace
}  // namespace fdslam::place
