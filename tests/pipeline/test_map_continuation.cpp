// A run that starts inside a saved map (issue 19): System::adopt_map takes the map's anchored sub-maps, the
// new frames are relocalised into its frame, and a run that never finds the map leaves it the map.
#include <gtest/gtest.h>

#include <cmath>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/eval/trajectory_error.hpp"
#include "fdslam/pipeline/map_archive.hpp"
#include "fdslam/pipeline/system.hpp"
#include "synthetic_sequence.hpp"
#include "test_data.hpp"

namespace fdslam::pipeline {
namespace {

std::vector<std::size_t> every_second(std::size_t first, std::size_t end) {
  std::vector<std::size_t> frames;
  for (std::size_t i = first; i < end; i += 2) frames.push_back(i);
  return frames;
}

/// The synthetic loop without noise, and a saved map of session one in a temporary folder.
class MapContinuation : public ::testing::Test {
 protected:
  /// Session one: `frames` of the sequence, saved into map_folder() and loaded back. Its trajectory goes
  /// into first_.
  MapArchive first_session(const std::vector<std::size_t>& frames) {
    System system(c_, seq_.camera());
    for (const std::size_t i : frames) system.process(seq_.frame(i));
    system.finish();
    EXPECT_TRUE(system.backend_errors().empty());
    EXPECT_EQ(system.lost_frames(), 0u);
    first_ = system.trajectory();
    save_map(system.submaps(), seq_.camera(), map_folder());
    return load_map(map_folder(), c_.tsdf);
  }
  std::string map_folder() const { return tmp_ / "map"; }

  const SyntheticSequence seq_{/*noise=*/false};
  PipelineConfig c_ = small_config();
  fdslam::testing::TempDir tmp_;
  std::vector<io::StampedPose> first_;
};

// Session one maps the start of the synthetic loop (frames 0-118); session two walks its end (480-598),
// which comes back to the start. Its first frame is lost to the map until one of its frames is
// relocalised against a loaded keyframe; then its trajectory is in session one's world frame, and the two
// trajectories together fit the ground truth with one alignment.
TEST_F(MapContinuation, ASecondSessionIsRelocalisedIntoTheSavedMap) {
  MapArchive map = first_session(every_second(0, 120));
  const std::size_t saved = map.submaps.size();
  ASSERT_GE(saved, 1u);

  System system(c_, seq_.camera());
  EXPECT_EQ(system.adopt_map(std::move(map)), saved);
  EXPECT_EQ(system.loaded_submaps(), saved);
  const std::vector<std::size_t> frames = every_second(480, 600);
  for (const std::size_t i : frames) system.process(seq_.frame(i));
  system.finish();
  EXPECT_TRUE(system.backend_errors().empty());
  ASSERT_GE(system.relocalisations().size(), 1u);
  const RelocalisationEvent& r = system.relocalisations().front();
  std::cout << "frame " << r.frame << " relocalised against loaded sub-map " << r.target << " ("
            << r.feature_inliers << " ORB inliers), tracked fraction " << system.tracked_fraction() << "\n";
  EXPECT_LT(std::size_t(r.target), saved);
  EXPECT_GE(system.tracked_fraction(), 0.9);
  EXPECT_FALSE(system.largest_map_kept());
  for (std::size_t i = 0; i < system.submaps().size(); ++i) {
    EXPECT_EQ(system.submaps()[i].loaded, i < saved) << i;
    EXPECT_TRUE(system.submaps()[i].anchored) << i;
  }
  EXPECT_TRUE(within(system.submaps()[0].T_world_submap, 1e-3, 0.1)) << "the saved map's world stays";

  // Each frame of session two against the ground truth in session one's world (its first frame).
  const std::vector<io::StampedPose> second = system.trajectory();
  double worst = 0.0;
  for (const FrameRecord& f : system.frames())
    if (system.pose_known(f)) {
      worst = std::max(worst, world_pose_error(seq_, system, f).translation().norm());
    }
  std::cout << "session two: worst error in session one's frame " << worst << " m\n";
  EXPECT_LT(worst, 0.05);
  std::vector<io::StampedPose> joint = first_;
  joint.insert(joint.end(), second.begin(), second.end());
  std::vector<std::size_t> all = every_second(0, 120);
  for (const std::size_t i : frames) all.push_back(i);
  const double ate = eval::evaluate_ate(ground_truth_of(seq_, all), joint).translation.rmse;
  std::cout << "joint ATE " << ate << " m\n";
  EXPECT_LT(ate, 0.02);
}

// Session two starts where session one mapped (frames 40-98 after 0-58): its very first frame, which
// starts its sub-map without being tracked, is relocalised.
TEST_F(MapContinuation, ASecondSessionStartingInTheMapIsRelocalisedAtItsFirstFrame) {
  MapArchive map = first_session(every_second(0, 60));
  System system(c_, seq_.camera());
  system.adopt_map(std::move(map));
  for (const std::size_t i : every_second(40, 100)) system.process(seq_.frame(i));
  system.finish();
  ASSERT_GE(system.relocalisations().size(), 1u);
  EXPECT_EQ(system.relocalisations().front().frame, 40u);
  EXPECT_EQ(system.tracked_fraction(), 1.0);
  for (const FrameRecord& f : system.frames())
    EXPECT_LT(world_pose_error(seq_, system, f).translation().norm(), 0.02) << f.index;
}

// Session two never sees the saved map (relocalisation and loops off): the loaded map stays the map, as
// saved, and session two's frames have no known pose (the larger segment does not replace a loaded map).
TEST_F(MapContinuation, ASessionThatNeverFindsTheMapLeavesItTheMap) {
  MapArchive map = first_session(every_second(0, 40));
  std::vector<Pose> saved_poses;
  for (const Submap& s : map.submaps) saved_poses.push_back(s.T_world_submap);
  c_.relocalisation.enabled = false;
  c_.place_recognition.enabled = false;
  c_.loops.enabled = false;
  System system(c_, seq_.camera());
  system.adopt_map(std::move(map));
  for (const std::size_t i : every_second(300, 360)) system.process(seq_.frame(i));
  system.finish();
  EXPECT_FALSE(system.largest_map_kept());
  EXPECT_TRUE(system.trajectory().empty());
  EXPECT_EQ(system.tracked_fraction(), 0.0);
  for (std::size_t i = 0; i < saved_poses.size(); ++i) {
    EXPECT_TRUE(system.submaps()[i].anchored) << i;
    EXPECT_TRUE(within(saved_poses[i].inverse() * system.submaps()[i].T_world_submap, 1e-6, 1e-4)) << i;
  }
  for (std::size_t i = saved_poses.size(); i < system.submaps().size(); ++i)
    EXPECT_FALSE(system.submaps()[i].anchored) << i;
}

// Localising only: frames 20-58 and then, after a jump, 10-28 of the part that session one mapped (0-58)
// are tracked in the loaded map or relocalised against its keyframes; the map does not change.
TEST_F(MapContinuation, LocalisingOnlyTracksInTheMapWithoutChangingIt) {
  MapArchive map = first_session(every_second(0, 60));
  std::vector<std::size_t> blocks;
  for (const Submap& s : map.submaps) blocks.push_back(s.volume->pin()->num_blocks());
  c_.localise_only = true;
  System system(c_, seq_.camera());
  EXPECT_THROW(system.process(seq_.frame(0)), InputError) << "nothing to localise in";
  System localiser(c_, seq_.camera());
  localiser.adopt_map(std::move(map));
  std::vector<std::size_t> frames = every_second(20, 60);
  for (const std::size_t i : every_second(10, 30)) frames.push_back(i);
  for (const std::size_t i : frames) localiser.process(seq_.frame(i));
  localiser.finish();
  ASSERT_GE(localiser.relocalisations().size(), 2u) << "the first frame, and after the jump";
  EXPECT_EQ(localiser.relocalisations().front().frame, 20u);
  EXPECT_GE(localiser.tracked_fraction(), 0.95);
  for (const FrameRecord& f : localiser.frames()) {
    if (!localiser.pose_known(f)) continue;
    EXPECT_LT(world_pose_error(seq_, localiser, f).translation().norm(), 0.02) << f.index;
    EXPECT_EQ(f.timing.integration, 0.0);
  }
  ASSERT_EQ(localiser.submaps().size(), blocks.size()) << "no new sub-map";
  for (std::size_t i = 0; i < blocks.size(); ++i)
    EXPECT_EQ(localiser.submaps()[i].volume->pin()->num_blocks(), blocks[i]) << "nothing integrated";
  EXPECT_TRUE(localiser.backend_reports().empty());
}

TEST_F(MapContinuation, AMapOfAnotherCameraOrWithoutAnchoredSubmapsIsRefused) {
  MapArchive map = first_session(every_second(0, 10));
  PinholeCamera other = seq_.camera();
  other.fx *= 1.1;
  System system(c_, other);
  EXPECT_THROW(
      {
        try {
          system.adopt_map(std::move(map));
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("camera"), std::string::npos) << e.what();
          throw;
        }
      },
      InputError);

  MapArchive unanchored = load_map(map_folder(), c_.tsdf);
  for (Submap& s : unanchored.submaps) s.anchored = false;
  System again(c_, seq_.camera());
  EXPECT_THROW(again.adopt_map(std::move(unanchored)), InputError);
}

}  // namespace
}  // namespace fdslam::pipeline
