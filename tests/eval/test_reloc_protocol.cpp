#include <gtest/gtest.h>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/eval/reloc_protocol.hpp"
#include "map/map_test_util.hpp"

namespace fdslam::eval {
namespace {

Pose pose(double x, double yaw) {
  Pose T = Pose::Identity();
  T.linear() = so3_exp(Vec3(0.0, yaw, 0.0));
  T.translation() = Vec3(x, 0.0, 0.0);
  return T;
}

TEST(RelocProtocol, SelectsFramesOnRotationOrTranslation) {
  // 0.05 m steps: every fourth frame is 0.2 m from the last selected one; then pure 0.11 rad turns.
  std::vector<Pose> poses;
  for (int i = 0; i <= 8; ++i) poses.push_back(pose(0.05 * i, 0.0));
  for (int i = 1; i <= 4; ++i) poses.push_back(pose(0.4, 0.11 * i));
  const auto s = select_frames(poses, RelocProtocol{});
  EXPECT_EQ(s, (std::vector<std::size_t>{0, 4, 8, 10, 12}));
}

TEST(RelocProtocol, DrawsOnlyCovisiblePairsRepeatably) {
  map::testing::AnalyticScene scene;
  scene.has_sphere = false;
  const PinholeCamera camera = map::testing::small_camera();
  const double width = 1.5 * camera.width / camera.fx;  // view width on the plane
  std::vector<Pose> poses;
  for (int i = 0; i < 6; ++i) poses.push_back(pose(0.25 * width * i, 0.0));
  const auto depth = [&](std::size_t i) { return map::testing::render(scene, camera, poses[i]).depth; };
  RelocProtocol p;
  p.min_translation = 0.0;
  const std::vector<std::size_t> all{0, 1, 2, 3, 4, 5};
  const auto pairs = draw_covisible_pairs(all, poses, depth, camera, p);
  // Overlap 1 - 0.25 k for frames k apart: k = 1, 2 share view (0.75, 0.5), k >= 3 (0.25) do not.
  EXPECT_EQ(pairs.size(), 5u + 4u);
  for (const FramePair& q : pairs) {
    EXPECT_LT(q.a, q.b);
    EXPECT_LE(q.b - q.a, 2u);
    EXPECT_NEAR(q.overlap, 1.0 - 0.25 * double(q.b - q.a), 0.05);
  }
  p.max_pairs = 4;
  const auto a = draw_covisible_pairs(all, poses, depth, camera, p);
  const auto b = draw_covisible_pairs(all, poses, depth, camera, p);
  ASSERT_EQ(a.size(), 4u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(std::tie(a[i].a, a[i].b), std::tie(b[i].a, b[i].b));
}

TEST(RelocProtocol, ScoresAndSummarises) {
  const Pose truth = pose(1.0, 0.5);
  const PairOutcome exact = score_pair(truth, truth, true);
  EXPECT_NEAR(exact.translation_error, 0.0, 1e-12);
  EXPECT_NEAR(exact.rotation_error, 0.0, 1e-6);
  const PairOutcome off = score_pair(pose(1.3, 0.5), truth, true);  // 0.3 m off: a failure
  EXPECT_NEAR(off.translation_error, 0.3, 1e-12);
  const PairOutcome none = score_pair(Pose::Identity(), truth, false);
  EXPECT_NEAR(none.rotation_error, 0.5, 1e-9);
  std::vector<PairOutcome> all{exact, off, none, exact};
  all[0].ms = 1.0;
  all[1].ms = 3.0;
  all[2].ms = 2.0;
  all[3].ms = 10.0;
  const MethodSummary s = summarise(all, RelocProtocol{});
  EXPECT_EQ(s.pairs, 4u);
  EXPECT_EQ(s.estimated, 3u);
  EXPECT_DOUBLE_EQ(s.success_rate, 0.5);
  EXPECT_NEAR(s.trans_rmse, std::sqrt((0.09 + 1.0) / 4.0), 1e-9);
  EXPECT_NEAR(s.rot_rmse_deg, std::sqrt(0.25 / 4.0) * 180.0 / M_PI, 1e-6);
  EXPECT_DOUBLE_EQ(s.ms_per_pair, 2.5);
}

TEST(RelocProtocol, RejectsBadSettings) {
  RelocProtocol p;
  p.success_rotation = 0.0;
  EXPECT_THROW(p.validate("p"), InputError);
  p = RelocProtocol{};
  p.covisibility.alpha = 1.5;
  EXPECT_THROW(p.validate("p"), InputError);
}

}  // namespace
}  // namespace fdslam::eval
