// The front-end on its own, against an atlas the test builds: which sub-map the model comes from (the
// hand-over), and frames tracked against it to millimetres. Synthetic loop, exact ground truth, 320x240.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fdslam/core/se3.hpp"
#include "fdslam/pipeline/atlas.hpp"
#include "fdslam/pipeline/frontend.hpp"
#include "stage_scene.hpp"

namespace fdslam::pipeline {
namespace {

/// What System does with a frame placed at T_world_camera in the active sub-map: integrate it, ray-cast
/// the model for the next frame, keep the record, end the frame.
void integrate(Frontend& frontend, Atlas& atlas, const StageScene& s, const RgbdFrame& f,
               const Pose& T_world_camera, FrameRecord& record) {
  const Pose T_submap_camera = atlas.active().T_world_submap.inverse() * T_world_camera;
  atlas.integrate(f, f.colour, s.seq.camera(), T_submap_camera);
  frontend.refresh_model(atlas, T_world_camera, f.depth, record);
  atlas.extend_active(f.index);
  record.submap = atlas.active().id;
  record.T_submap_camera = T_submap_camera;
  atlas.add_frame(record);
  frontend.end_frame(f, atlas);
}

// While a sub-map started from a keyframe is young, the model is the previous sub-map's (the new one holds
// a frame or two): for the keyframe and the handover_frames frames after it (the frame count is the
// sub-map's range before the current frame). A sub-map started by a loss is tracked against at once.
TEST(Frontend, TheHandOverTracksAgainstThePreviousSubmapForItsFrames) {
  const StageScene s;
  PipelineConfig c = small_config();
  c.use_backend = false;
  c.submaps.handover_frames = 3;
  c.submaps.handover_min_coverage = 0.0;  // the previous sub-map always covers enough
  c.model_refresh.max_frames = 1;         // a ray-cast after every frame
  Frontend frontend(c, s.seq.camera());
  Atlas atlas(c.tsdf);
  std::vector<std::size_t> model_submap;
  for (std::size_t i = 0; i < 14; ++i) {
    const RgbdFrame f = s.seq.frame(i);
    FrameRecord record;
    record.index = i;
    frontend.begin_frame(f, record);
    const Pose T_world_camera = s.T_a_b(0, i);
    if (i == 0 || i == 5 || i == 12) atlas.start_submap(f, T_world_camera, /*lost=*/i == 12);
    integrate(frontend, atlas, s, f, T_world_camera, record);
    model_submap.push_back(frontend.model_submap());
    EXPECT_EQ(record.model_raycasts, 1) << "frame " << i;
  }
  const std::vector<std::size_t> expected = {0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 2, 2};
  EXPECT_EQ(model_submap, expected);
  EXPECT_LT(pose_error(frontend.T_world_model(atlas), s.T_a_b(0, 13)).translation, 1e-9)
      << "the model is ray-cast at the last frame's pose";
}

// Frame by frame from the constant-velocity guess, each frame integrated at its tracked pose: the
// trajectory stays within millimetres of the truth (3-6 mm over these 20 frames with 2 cm voxels and a
// 160x120 model, as System gives), and the figures of the kept result are recorded.
TEST(Frontend, FramesAreTrackedAgainstTheModelToMillimetres) {
  const StageScene s;
  PipelineConfig c = small_config();
  c.use_backend = false;
  Frontend frontend(c, s.seq.camera());
  Atlas atlas(c.tsdf);
  for (std::size_t i = 0; i < 20; ++i) {
    const RgbdFrame f = s.seq.frame(i);
    FrameRecord record;
    record.index = i;
    frontend.begin_frame(f, record);
    Pose T_world_camera = Pose::Identity();
    if (i == 0) {
      atlas.start_submap(f, T_world_camera, false);
    } else {
      T_world_camera = frontend.track(f, atlas, record);
      ASSERT_FALSE(record.lost) << "frame " << i;
      EXPECT_GT(record.inlier_fraction, 0.5);
      EXPECT_GT(record.iterations, 0);
      const PoseError error = pose_error(s.T_a_b(0, i), T_world_camera);
      EXPECT_LT(error.translation, 0.01) << "frame " << i;
      EXPECT_LT(error.rotation_deg, 0.2) << "frame " << i;
    }
    integrate(frontend, atlas, s, f, T_world_camera, record);
  }
}

}  // namespace
}  // namespace fdslam::pipeline
