// The localiser on its own: in a loaded map, the first frame is relocalised against the map's keyframes,
// the next ones are tracked from the motion guess, and a frame it cannot place has no pose; the map is not
// changed. Synthetic loop, exact ground truth, 320x240.
#include <gtest/gtest.h>

#include "fdslam/core/se3.hpp"
#include "fdslam/pipeline/atlas.hpp"
#include "fdslam/pipeline/frontend.hpp"
#include "fdslam/pipeline/localiser.hpp"
#include "fdslam/pipeline/relocaliser.hpp"
#include "stage_scene.hpp"

namespace fdslam::pipeline {
namespace {

TEST(Localiser, FramesAreLocalisedInALoadedMapThatStaysAsItWas) {
  const StageScene s;
  PipelineConfig c = small_config();
  c.localise_only = true;
  c.use_backend = false;
  MapArchive map;
  map.camera = s.seq.camera();
  Submap loaded;
  const RgbdFrame kf = s.seq.frame(0);
  loaded.keyframe = {0, kf.timestamp, std::make_shared<KeyframeImages>(kf.colour, kf.depth)};
  loaded.volume = s.submap(0, 10);
  map.submaps.push_back(loaded);
  Atlas atlas(c.tsdf);
  ASSERT_EQ(atlas.adopt(map), 1u);
  const std::size_t blocks = atlas.submap(0).volume->pin()->num_blocks();

  Frontend frontend(c, s.seq.camera());
  const auto verifier = std::make_shared<const AlignmentVerifier>(c.tracker, frontend.model_camera());
  Relocaliser relocaliser(c, s.seq.camera(), verifier, nullptr);
  const Localiser localiser(c.submaps);
  for (std::size_t i = 3; i < 9; ++i) {
    const RgbdFrame f = s.seq.frame(i);
    FrameRecord record;
    record.index = i;
    frontend.begin_frame(f, record);
    localiser.process(f, record, frontend, atlas, relocaliser);
    atlas.add_frame(record);
    frontend.end_frame(f, atlas);
    ASSERT_EQ(record.submap, 0) << "frame " << i;
    EXPECT_FALSE(record.lost) << "frame " << i;
    const PoseError error = pose_error(s.T_a_b(0, i), atlas.T_world_camera(record));
    EXPECT_LT(error.translation, 0.01) << "frame " << i;
    EXPECT_LT(error.rotation_deg, 0.3) << "frame " << i;
  }
  ASSERT_EQ(atlas.relocalisations().size(), 1u) << "only the first frame needs the keyframes";
  EXPECT_EQ(atlas.relocalisations()[0].frame, 3u);
  EXPECT_TRUE(atlas.found_loaded_map());

  RgbdFrame blank = s.seq.frame(9);
  blank.depth.setTo(0.0f);
  blank.colour.setTo(cv::Scalar(0, 0, 0));
  FrameRecord record;
  frontend.begin_frame(blank, record);
  localiser.process(blank, record, frontend, atlas, relocaliser);
  EXPECT_EQ(record.submap, -1) << "no pose";
  EXPECT_TRUE(record.lost);
  EXPECT_EQ(atlas.submaps().size(), 1u);
  EXPECT_EQ(atlas.submap(0).volume->pin()->num_blocks(), blocks) << "nothing is integrated";
}

}  // namespace
}  // namespace fdslam::pipeline
