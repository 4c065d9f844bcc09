// fdslam fuse (a reference mesh from the ground-truth poses) and eval recon --align (the reconstruction
// moved by a trajectory's ATE alignment), on a synthetic sequence whose scene mesh is exact.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_test_util.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/io/ply.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "test_data.hpp"

namespace fdslam::app {
namespace {

using testing::cli;
using testing::read_json;

class FuseCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(cli({"synth", seq_, "--first", "20", "--width", "160", "--height", "120", "--noise", "off"}),
              0);
    std::ofstream(tmp_ / "c.yaml") << "pipeline:\n  tsdf:\n    voxel_size: 0.02\n    truncation: 0.06\n";
  }
  fdslam::testing::TempDir tmp_;
  const std::string seq_ = tmp_ / "seq";
};

// The ground-truth fusion in the world frame lies on the scene mesh; with --origin first it is the same
// surface moved by the inverse of the first frame's pose.
TEST_F(FuseCommand, FusesTheGroundTruthPosesIntoAMeshOnTheScene) {
  std::string text, err;
  ASSERT_EQ(cli({"-c", tmp_ / "c.yaml", "fuse", seq_, "--origin", "world", "--out", tmp_ / "world.ply"},
                &text, &err),
            0)
      << err;
  EXPECT_NE(text.find("fused 20 frames"), std::string::npos) << text;
  ASSERT_EQ(
      cli({"eval", "recon", tmp_ / "world.ply", seq_ + "/scene_mesh.ply", "--save-json", tmp_ / "world.json"},
          &text, &err),
      0)
      << err;
  const double on_scene = read_json(tmp_ / "world.json")["mean"].get<double>();
  EXPECT_LT(on_scene, 0.01) << "within half a voxel of the scene";

  ASSERT_EQ(cli({"-c", tmp_ / "c.yaml", "fuse", seq_, "--out", tmp_ / "first.ply"}, &text, &err), 0) << err;
  const TriangleMesh first = io::read_ply(tmp_ / "first.ply");
  const Pose T_world_first = io::read_tum_trajectory(seq_ + "/groundtruth.txt").front().T_world_camera;
  TriangleMesh moved = first;
  for (auto& v : moved.vertices) v = (T_world_first * v.cast<double>()).cast<float>();
  io::write_ply(tmp_ / "moved.ply", moved);
  ASSERT_EQ(
      cli({"eval", "recon", tmp_ / "moved.ply", seq_ + "/scene_mesh.ply", "--save-json", tmp_ / "moved.json"},
          &text, &err),
      0)
      << err;
  EXPECT_LT(read_json(tmp_ / "moved.json")["mean"].get<double>(), 0.01);
  ASSERT_EQ(cli({"eval", "recon", tmp_ / "first.ply", seq_ + "/scene_mesh.ply", "--save-json",
                 tmp_ / "unmoved.json"},
                &text, &err),
            0);
  EXPECT_GT(read_json(tmp_ / "unmoved.json")["mean"].get<double>(), 3.0 * on_scene) << "another frame";
}

// --align moves the first-frame mesh back with the ATE alignment of the trajectory it was made in (the
// ground truth re-based on its first frame) to the ground truth.
TEST_F(FuseCommand, EvalReconAlignsByTheTrajectories) {
  std::string text, err;
  ASSERT_EQ(cli({"-c", tmp_ / "c.yaml", "fuse", seq_, "--out", tmp_ / "first.ply"}, &text, &err), 0) << err;
  std::vector<io::StampedPose> rebased = io::read_tum_trajectory(seq_ + "/groundtruth.txt");
  const Pose T_first_world = rebased.front().T_world_camera.inverse();
  for (auto& p : rebased) p.T_world_camera = T_first_world * p.T_world_camera;
  io::write_tum_trajectory(tmp_ / "rebased.txt", rebased);
  ASSERT_EQ(cli({"eval", "recon", tmp_ / "first.ply", seq_ + "/scene_mesh.ply", "--align",
                 seq_ + "/groundtruth.txt", tmp_ / "rebased.txt", "--save-json", tmp_ / "aligned.json"},
                &text, &err),
            0)
      << err;
  EXPECT_NE(text.find("aligned by the ATE alignment"), std::string::npos) << text;
  EXPECT_LT(read_json(tmp_ / "aligned.json")["mean"].get<double>(), 0.01);
  EXPECT_EQ(cli({"eval", "recon", tmp_ / "first.ply", seq_ + "/scene_mesh.ply", "--align",
                 seq_ + "/groundtruth.txt"},
                nullptr, &err),
            2)
      << "--align takes two trajectories";
}

TEST_F(FuseCommand, BadArgumentsAreRefused) {
  std::string err;
  EXPECT_EQ(cli({"fuse", seq_, "--out", tmp_.path().string()}, nullptr, &err), 2);
  EXPECT_NE(err.find("is a folder"), std::string::npos) << err;
  EXPECT_EQ(cli({"fuse", seq_, "--origin", "middle"}, nullptr, &err), 2);
  EXPECT_EQ(cli({"fuse", tmp_ / "missing"}, nullptr, &err), 2);
}

}  // namespace
}  // namespace fdslam::app
