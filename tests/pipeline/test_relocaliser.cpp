// The relocaliser on its own: a frame of an unanchored segment is relocalised against the anchored
// sub-maps' keyframes on the first every_frames tracked frames of the segment and every every_frames-th
// after them, to the true pose; nothing when relocalisation is off. Synthetic loop, exact ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fdslam/core/se3.hpp"
#include "fdslam/pipeline/atlas.hpp"
#include "fdslam/pipeline/frontend.hpp"
#include "fdslam/pipeline/relocaliser.hpp"
#include "stage_scene.hpp"

namespace fdslam::pipeline {
namespace {

/// Sub-map 0 holds frames 0-9 at their true poses; sub-map 1 starts lost at frame 10 at a wrong guess.
/// Then the relocaliser sees frame 3's view `calls` times as tracked frames of the unanchored segment;
/// returns, per call, whether it relocalised, and the last relocalisation.
struct Cadence {
  std::vector<bool> relocalised;
  std::optional<SegmentAnchor> last;
};

Cadence run(const StageScene& s, const PipelineConfig& c, int calls) {
  Frontend frontend(c, s.seq.camera());
  Atlas atlas(c.tsdf);
  const auto verifier = std::make_shared<const AlignmentVerifier>(c.tracker, frontend.model_camera());
  Relocaliser relocaliser(c, s.seq.camera(), verifier, nullptr);
  atlas.start_submap(s.seq.frame(0), Pose::Identity(), false);
  for (std::size_t i = 0; i < 10; ++i) {
    const RgbdFrame f = s.seq.frame(i);
    atlas.integrate(f, f.colour, s.seq.camera(), s.T_a_b(0, i));
  }
  Pose guess = Pose::Identity();
  guess.translation() = Vec3(1.0, 0.0, 0.5);
  atlas.start_submap(s.seq.frame(10), guess, /*lost=*/true);
  relocaliser.segment_lost(std::nullopt);
  EXPECT_FALSE(relocaliser.busy());
  EXPECT_FALSE(relocaliser.collect(atlas, /*wait=*/true)) << "no descriptor task without a place database";
  Cadence out;
  RgbdFrame view = s.seq.frame(3);
  for (int k = 0; k < calls; ++k) {
    view.index = 11 + std::size_t(k);
    FrameRecord record;
    record.index = view.index;
    record.submap = 1;
    frontend.begin_frame(view, record);
    atlas.add_frame(record);
    const std::optional<SegmentAnchor> a = relocaliser.track_unanchored(view, frontend, atlas);
    out.relocalised.push_back(a.has_value());
    if (a) out.last = a;
    frontend.end_frame(view, atlas);
  }
  return out;
}

TEST(Relocaliser, AnUnanchoredSegmentIsRelocalisedOnItsFirstFramesThenEveryFew) {
  const StageScene s;
  PipelineConfig c = small_config();
  c.use_backend = false;
  c.relocalisation.every_frames = 3;
  const Cadence cadence = run(s, c, 10);
  const std::vector<bool> expected = {true, true, true, false, false, true, false, false, true, false};
  EXPECT_EQ(cadence.relocalised, expected);
  ASSERT_TRUE(cadence.last);
  const SegmentAnchor& a = *cadence.last;
  EXPECT_EQ(a.relocalisation.submap, 0);
  EXPECT_EQ(a.by, RelocalisationEvent::By::Frame);
  EXPECT_EQ(a.frame_index, 19u);
  EXPECT_GE(a.relocalisation.feature_inliers, c.relocalisation.min_inliers);
  EXPECT_GE(a.relocalisation.inlier_fraction, c.verification.min_inlier_fraction);
  const PoseError error = pose_error(s.T_a_b(0, 3), a.relocalisation.T_submap_camera);
  EXPECT_LT(error.translation, 0.005);
  EXPECT_LT(error.rotation_deg, 0.3);
}

TEST(Relocaliser, NothingIsRelocalisedWhenRelocalisationIsOff) {
  const StageScene s;
  PipelineConfig c = small_config();
  c.use_backend = false;
  c.relocalisation.enabled = false;
  EXPECT_EQ(run(s, c, 4).relocalised, std::vector<bool>(4, false));
}

}  // namespace
}  // namespace fdslam::pipeline
