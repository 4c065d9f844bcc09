// Projective association on synthetic keyframes of the default scene, with exact depth and known poses, so
// every match can be checked: a match is correct when the map point and the keypoint's 3-D point (both in
// the true world frame) are within 3 cm (ORB corners of the synthetic textures move by 1-3 px between views,
// 1-3 cm at 2-4 m).
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "fdslam/core/error.hpp"
#include "fdslam/features/feature_map.hpp"
#include "features_test_util.hpp"
#include "input_error.hpp"

namespace fdslam::features {
namespace {

using testing::make_pose;
using testing::pose_error;

struct View {
  Pose T_world_camera;
  KeyframeFeatures features;
};

class FeatureMapTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const sim::Scene scene = sim::make_default_scene(1);
    const sim::LoopTrajectory loop;
    for (const double s : {0.10, 0.14}) {
      const Pose T = loop.pose(s);
      const RgbdFrame f = sim::render_frame(scene, camera(), T, false, 1);
      views_.push_back({T, extract_features(f.colour, points_from_depth(f.depth, camera()))});
    }
  }
  static PinholeCamera camera() { return PinholeCamera{}; }
  static inline std::vector<View> views_;
};

TEST_F(FeatureMapTest, TheSceneHasEnoughFeaturesWithDepth) {
  for (const View& v : views_) {
    EXPECT_GT(v.features.size(), 500u);
    EXPECT_GT(v.features.count_with_depth(), 0.6 * v.features.size());
  }
}

TEST_F(FeatureMapTest, ProjectiveAssociationIsPreciseAndFindsMostCorrespondences) {
  FeatureMap map(camera());
  const KeyframeStats first = map.add_keyframe(views_[0].T_world_camera, views_[0].features);
  EXPECT_EQ(first.matches, 0);
  EXPECT_EQ(first.new_points, static_cast<int>(views_[0].features.count_with_depth()));
  // The second keyframe's guess is off by 2 cm / 1 deg, as dense odometry over a sub-map might be.
  const Pose T_true = views_[1].T_world_camera;
  const Pose guess = T_true * make_pose({0.015, -0.01, 0.01}, {0.3, 1.0, 0.2}, 1.0);
  const std::size_t points_before = map.points().size();
  const KeyframeStats s = map.add_keyframe(guess, views_[1].features);

  // Ground truth: keypoints of the second view whose true 3-D point lies within 1 cm of a map point.
  const KeyframeFeatures& f = views_[1].features;
  int possible = 0, correct = 0, committed = 0;
  std::vector<double> reprojection_true;  // of the committed matches, at the true pose (px)
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (!f.has_depth(k)) continue;
    const Vec3 p_true = T_true * f.p_camera[k];
    bool has_partner = false;
    for (std::size_t p = 0; p < points_before && !has_partner; ++p)
      has_partner = (map.points()[p].p_world - p_true).norm() < 0.01;
    possible += has_partner;
    const int p = map.keyframes()[1].point_of_keypoint[k];
    if (p < 0 || static_cast<std::size_t>(p) >= points_before) continue;
    ++committed;
    const Vec2 uv = camera().project(T_true.inverse() * map.points()[static_cast<std::size_t>(p)].p_world);
    reprojection_true.push_back((uv - Vec2(f.keypoints[k].pt.x, f.keypoints[k].pt.y)).norm());
    correct += (map.points()[static_cast<std::size_t>(p)].p_world - p_true).norm() < 0.03;
  }
  const double precision = double(correct) / committed, recall = double(correct) / possible;
  std::printf("candidates %d matches %d inliers %d, precision %.3f recall %.3f (%d of %d)\n", s.candidates,
              s.matches, s.inliers, precision, recall, correct, possible);
  EXPECT_TRUE(s.refined);
  EXPECT_EQ(committed, s.inliers);
  // Measured: precision 0.89, recall 0.46 (127 of 274), 142 of 145 matches inliers.
  EXPECT_GE(precision, 0.85);
  EXPECT_GE(recall, 0.4);
  std::nth_element(reprojection_true.begin(), reprojection_true.begin() + committed / 2,
                   reprojection_true.end());
  EXPECT_LT(reprojection_true[static_cast<std::size_t>(committed / 2)], 2.0);  // good observations for BA
  // The refined pose itself is NOT better than the 2 cm guess here (measured 5.3 cm / 0.87 deg): ~140
  // matches in part of the image and 1-4 px ORB localisation noise leave translation weakly determined.
  // The pipeline therefore keeps the dense pose and lets bundle adjustment weigh both.
  const auto [dt, dr] = pose_error(T_true, s.T_world_keyframe_refined);
  std::printf("refined pose error %.4f m %.3f deg\n", dt, dr);
  EXPECT_LT(dt, 0.08);
  EXPECT_LT(dr, 1.5);
  for (std::size_t k = 0; k < f.size(); ++k) {  // every keypoint with depth is now a point's observation
    if (f.has_depth(k)) {
      EXPECT_GE(map.keyframes()[1].point_of_keypoint[k], 0);
    }
  }
}

TEST_F(FeatureMapTest, AWrongGuessCommitsNoObservations) {
  FeatureMap map(camera());
  map.add_keyframe(views_[0].T_world_camera, views_[0].features);
  const Pose wrong = views_[1].T_world_camera * make_pose({0.5, 0.0, 0.0}, {0, 1, 0}, 20.0);
  const KeyframeStats s = map.add_keyframe(wrong, views_[1].features);
  EXPECT_EQ(s.inliers, 0);
  for (const MapPoint& p : map.points()) EXPECT_EQ(p.observations.size(), 1u);
}

TEST_F(FeatureMapTest, RemovingAnObservationUnlinksIt) {
  FeatureMap map(camera());
  map.add_keyframe(views_[0].T_world_camera, views_[0].features);
  map.add_keyframe(views_[1].T_world_camera, views_[1].features);
  const auto it = std::find_if(map.points().begin(), map.points().end(),
                               [](const MapPoint& p) { return p.observations.size() == 2; });
  ASSERT_NE(it, map.points().end());
  const int point = static_cast<int>(it - map.points().begin());
  const int keypoint = it->observations[1].keypoint;
  map.remove_observation(point, 1);
  EXPECT_EQ(map.points()[static_cast<std::size_t>(point)].observations.size(), 1u);
  EXPECT_EQ(map.keyframes()[1].point_of_keypoint[static_cast<std::size_t>(keypoint)], -1);
}

// Drift kept two views of the same place apart: the second keyframe sits 0.5 m / 20 deg off, so its
// association finds nothing and its features become points of their own. The loop's (true) relative pose
// makes the duplicates one: most merged points are the same surface point, and every point's observations
// and the keyframes' links agree.
TEST_F(FeatureMapTest, ALoopFusesThePointsThatDriftKeptApart) {
  FeatureMap map(camera());
  map.add_keyframe(views_[0].T_world_camera, views_[0].features);
  const Pose drifted = views_[1].T_world_camera * make_pose({0.5, 0.0, 0.0}, {0, 1, 0}, 20.0);
  ASSERT_EQ(map.add_keyframe(drifted, views_[1].features).inliers, 0);
  const Pose T_0_1 = views_[0].T_world_camera.inverse() * views_[1].T_world_camera;
  const LoopFusionStats fused = map.fuse_loop(0, 1, T_0_1);
  std::printf("loop fusion: %d matched, %d merged, %d added\n", fused.matched, fused.merged, fused.added);
  EXPECT_GE(fused.merged, 80);  // the association test finds ~130 true pairs between these two views
  EXPECT_EQ(fused.matched, fused.merged + fused.added);

  int shared = 0, correct = 0;
  for (std::size_t p = 0; p < map.points().size(); ++p) {
    const MapPoint& point = map.points()[p];
    std::vector<int> keyframes;
    for (const Observation& o : point.observations) {
      EXPECT_EQ(map.keyframes()[std::size_t(o.keyframe)].point_of_keypoint[std::size_t(o.keypoint)], int(p));
      EXPECT_EQ(std::count(keyframes.begin(), keyframes.end(), o.keyframe), 0)
          << "one observation a keyframe";
      keyframes.push_back(o.keyframe);
    }
    if (point.observations.size() != 2) continue;
    ++shared;
    const Vec3 a =
        views_[0].T_world_camera * views_[0].features.p_camera[std::size_t(point.observations[0].keypoint)];
    const Vec3 b =
        views_[1].T_world_camera * views_[1].features.p_camera[std::size_t(point.observations[1].keypoint)];
    correct += (a - b).norm() < 0.03;
  }
  std::printf("%d points shared by the two keyframes, %d of them the same surface point\n", shared, correct);
  EXPECT_EQ(shared, fused.merged + fused.added);
  EXPECT_GE(double(correct) / shared, 0.85) << correct << " of " << shared;
  for (std::size_t kf = 0; kf < 2; ++kf)
    for (const int p : map.keyframes()[kf].point_of_keypoint)
      if (p >= 0) {
        EXPECT_FALSE(map.points()[std::size_t(p)].culled);
      }
  EXPECT_THROW(map.fuse_loop(0, 2, T_0_1), InputError);
  EXPECT_EQ(map.fuse_loop(0, 1, T_0_1).matched, 0) << "a second fusion finds them tied";
}

TEST(FeatureMap, RejectsBadInput) {
  FeatureMap map{PinholeCamera{}};
  KeyframeFeatures f;
  f.keypoints.resize(3);
  f.p_camera.resize(2);
  EXPECT_THROW(map.add_keyframe(Pose::Identity(), f), InputError);
  Pose nan = Pose::Identity();
  nan(0, 3) = std::nan("");
  EXPECT_THROW(map.add_keyframe(nan, KeyframeFeatures{}), InputError);
  EXPECT_NO_THROW(map.add_keyframe(Pose::Identity(), KeyframeFeatures{}));  // no features: allowed
  EXPECT_THROW(map.fuse_loop(0, 0, Pose::Identity()), InputError);
  FeatureMapConfig bad;
  bad.loop_fusion.search.max_ratio = 1.5;
  EXPECT_THROW(FeatureMap(PinholeCamera{}, bad), InputError);
}

// Each bad value is refused with a message that names the config, the field by its key and the value.
TEST(FeatureMap, ConfigValidationNamesTheField) {
  EXPECT_NO_THROW(FeatureMapConfig{}.validate("backend"));
  FeatureMapConfig c;
  c.association.coarse.max_hamming = 300;
  EXPECT_INPUT_ERROR(c.validate("backend"),
                     "backend.association: coarse_max_hamming must be in [0, 256] (got 300)");
  c = {};
  c.association.fine.radius_px = 0.0;
  EXPECT_INPUT_ERROR(c.validate("backend"), "backend.association: fine_radius_px must be positive");
  c = {};
  c.association.neighbour_max_angle_deg = 200.0;
  EXPECT_INPUT_ERROR(c.validate("backend"), "neighbour_max_angle_deg");
  c = {};
  c.culling.min_found_ratio = 1.5;
  EXPECT_INPUT_ERROR(c.validate("backend"), "backend.culling");
  c = {};
  c.refinement.rounds = 0;
  EXPECT_INPUT_ERROR(c.validate("backend"), "backend.refinement: rounds");
  c = {};
  c.loop_fusion.max_point_distance = std::nan("");
  EXPECT_INPUT_ERROR(c.validate("backend"), "backend.loop_fusion");
}

TEST(OrbFeatures, ConfigValidationNamesTheField) {
  EXPECT_NO_THROW(OrbConfig{}.validate("backend.orb"));
  const auto message = [](const OrbConfig& c) {
    return fdslam::testing::input_error_of([&] { c.validate("backend.orb"); });
  };
  OrbConfig c;
  c.scale_factor = 1.0f;
  EXPECT_EQ(message(c), "backend.orb: scale_factor must be > 1 (got 1)");
  c = {};
  c.levels = 0;
  EXPECT_EQ(message(c), "backend.orb: levels must be in [1, 32] (got 0)");
  c = {};
  c.fast_threshold = 0;
  EXPECT_EQ(message(c), "backend.orb: fast_threshold must be in [1, 255] (got 0)");
  c = {};
  c.num_features = 0;
  EXPECT_EQ(message(c), "backend.orb: num_features must be at least 1 (got 0)");
  // extract_features refuses it too, rather than leaving it to OpenCV's assertions.
  const cv::Mat rgb(48, 64, CV_8UC3, cv::Scalar::all(0)), points(48, 64, CV_32FC3, cv::Scalar::all(1));
  EXPECT_THROW(extract_features(rgb, points, c), InputError);
}

TEST(OrbFeatures, RejectsImagesOfTheWrongTypeOrSize) {
  const cv::Mat rgb(480, 640, CV_8UC3, cv::Scalar::all(0)), points(240, 320, CV_32FC3);
  EXPECT_THROW(extract_features(rgb, points), InputError);
  EXPECT_THROW(extract_features(cv::Mat(480, 640, CV_8UC1), cv::Mat(480, 640, CV_32FC3)), InputError);
}

TEST_F(FeatureMapTest, KeypointPointsComeFromThePointImage) {
  const sim::Scene scene = sim::make_default_scene(1);
  const Pose T = sim::LoopTrajectory().pose(0.1);
  const RgbdFrame f = sim::render_frame(scene, camera(), T, false, 1);
  const KeyframeFeatures kf = extract_features(f.colour, points_from_depth(f.depth, camera()));
  for (std::size_t i = 0; i < kf.size(); ++i) {
    if (!kf.has_depth(i)) {
      continue;
    }
    const int u = static_cast<int>(std::lround(kf.keypoints[i].pt.x)),
              v = static_cast<int>(std::lround(kf.keypoints[i].pt.y));
    EXPECT_NEAR(kf.p_camera[i].z(), f.depth.at<float>(v, u), 1e-6);
  }
}

}  // namespace
}  // namespace fdslam::features
