// The link to the back-end: closed sub-maps go as keyframe jobs in order, an unanchored one (and those
// after it) waits until it is anchored or its segment is given up (force), and without a back-end nothing
// goes. Synthetic loop, 320x240.
#include <gtest/gtest.h>

#include <vector>

#include "fdslam/pipeline/atlas.hpp"
#include "fdslam/pipeline/backend_link.hpp"
#include "fdslam/pipeline/loop_closer.hpp"
#include "stage_scene.hpp"

namespace fdslam::pipeline {
namespace {

/// Sub-maps 0 (frames 0-4) and 1 (5-9) anchored, 2 started lost at frame 10 (10-14), 3 after it (15-19).
Atlas four_submaps(const StageScene& s, const PipelineConfig& c) {
  Atlas atlas(c.tsdf);
  for (std::size_t i = 0; i < 20; ++i) {
    const RgbdFrame f = s.seq.frame(i);
    if (i % 5 == 0) atlas.start_submap(f, s.T_a_b(0, i), /*lost=*/i == 10);
    atlas.integrate(f, f.colour, s.seq.camera(), atlas.active().T_world_submap.inverse() * s.T_a_b(0, i));
    atlas.extend_active(i);
  }
  return atlas;
}

std::vector<int> submitted(const StageScene& s, bool force) {
  PipelineConfig c = small_config();
  c.loops.enabled = false;
  Atlas atlas = four_submaps(s, c);
  EXPECT_FALSE(atlas.submap(2).anchored);
  const auto verifier = std::make_shared<const AlignmentVerifier>(c.tracker, s.seq.camera());
  const LoopCloser loops(c.loops, s.seq.camera(), verifier, nullptr);
  BackendLink link(c, s.seq.camera());
  EXPECT_TRUE(link.enabled());
  link.submit_closed(atlas, 2, loops, force);
  link.finish(atlas, loops, /*complete=*/false);  // waits for the jobs submitted, adds none
  EXPECT_TRUE(link.errors().empty());
  std::vector<int> keyframes;
  for (const backend::KeyframeReport& r : link.reports())
    if (r.keyframe >= 0) keyframes.push_back(r.keyframe);
  return keyframes;
}

TEST(BackendLink, AnUnanchoredSubmapWaitsUnlessItsSegmentIsGivenUp) {
  const StageScene s;
  EXPECT_EQ(submitted(s, /*force=*/false), (std::vector<int>{0, 1}));
  EXPECT_EQ(submitted(s, /*force=*/true), (std::vector<int>{0, 1, 2}));
}

// Synchronous (PipelineConfig::synchronous_backend): submit_closed returns once the worker has done the jobs,
// so their reports and poses are there at once, whatever the threads' timing.
TEST(BackendLink, ASynchronousLinkReturnsWhenTheWorkerIsDone) {
  const StageScene s;
  PipelineConfig c = small_config();
  c.loops.enabled = false;
  c.synchronous_backend = true;
  Atlas atlas = four_submaps(s, c);
  const auto verifier = std::make_shared<const AlignmentVerifier>(c.tracker, s.seq.camera());
  const LoopCloser loops(c.loops, s.seq.camera(), verifier, nullptr);
  BackendLink link(c, s.seq.camera());
  link.submit_closed(atlas, 1, loops);
  EXPECT_EQ(link.reports().size(), 2u) << "both jobs done before submit_closed returned";
  const Pose before = atlas.submap(1).T_world_submap;
  link.apply_poses(atlas);
  EXPECT_NE(atlas.submap(1).T_world_submap.matrix(), before.matrix()) << "bundle adjustment's poses, applied";
}

TEST(BackendLink, WithoutABackEndNothingGoes) {
  const StageScene s;
  PipelineConfig c = small_config();
  c.use_backend = false;
  Atlas atlas = four_submaps(s, c);
  const LoopCloser loops(c.loops, s.seq.camera(), nullptr, nullptr);
  BackendLink link(c, s.seq.camera());
  EXPECT_FALSE(link.enabled());
  link.submit_closed(atlas, 3, loops, /*force=*/true);
  link.finish(atlas, loops, /*complete=*/true);
  EXPECT_TRUE(link.reports().empty());
  EXPECT_TRUE(link.errors().empty());
}

}  // namespace
}  // namespace fdslam::pipeline
