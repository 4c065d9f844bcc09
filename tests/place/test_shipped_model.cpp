// The shipped model (models/place_descriptors.pt, see models/README.md) on a room it was not trained on.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/place/descriptor_model.hpp"
#include "fdslam/place/learned_method.hpp"
#include "fdslam/sim/random_scene.hpp"
#include "fdslam/sim/render.hpp"

namespace fdslam::place {
namespace {

/// Frame `i` of held-out room 7's 300-frame loop (320x240, noise on) fused alone, in its camera's frame.
ColouredCloud room_cloud(std::size_t i) {
  sim::SynthConfig config;
  config.scene = sim::SceneKind::Random;
  config.seed = 7;
  config.frames = 300;
  config.width = 320;
  config.height = 240;
  const sim::SceneAndLoop room = sim::make_synth_scene(config);
  const Pose T_world_camera = sim::trajectory(config, room.loop)[i];
  const RgbdFrame f = sim::render_frame(room.scene, config.camera(), T_world_camera, true, i);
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
// camera's vertical by up to 45 degrees. Measured (docs/place/model.md): the global descriptor moves less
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

}  // namespace
}  // namespace fdslam::place
