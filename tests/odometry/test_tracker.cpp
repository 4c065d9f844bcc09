#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <memory>

#include "fdslam/core/error.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/odometry/tracker.hpp"
#include "input_error.hpp"
#include "odometry_test_util.hpp"

namespace fdslam::odometry {
namespace {

using testing::kDeg;
using testing::make_pose;
using testing::pose_error;
using testing::surface_from_depth;

/// Renders the default scene once for the whole suite: a reference view A and B = A * typical_motion(),
/// both clean and noisy.
class TrackerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = std::make_unique<sim::Scene>(sim::make_default_scene(1));
    const PinholeCamera cam = testing::small_camera();
    const Pose T_a = testing::reference_view(), T_b = T_a * testing::typical_motion();
    for (int noisy = 0; noisy < 2; ++noisy) {
      a_[noisy] = sim::render_frame(*scene_, cam, T_a, noisy == 1, 11);
      b_[noisy] = sim::render_frame(*scene_, cam, T_b, noisy == 1, 12);
    }
  }
  static void TearDownTestSuite() { scene_.reset(); }

  static SurfaceImage model(bool noisy) {
    const RgbdFrame& f = a_[noisy ? 1 : 0];
    return surface_from_depth(f.depth, f.colour, testing::small_camera());
  }
  static FramePyramid frame(bool noisy) {
    const RgbdFrame& f = b_[noisy ? 1 : 0];
    return build_pyramid(f.depth, f.colour, testing::small_camera(), 3);
  }
  static TrackingResult track(const TrackerConfig& config, const Pose& guess, bool noisy = false) {
    return Tracker(config).track(model(noisy), frame(noisy), guess);
  }

  static inline std::unique_ptr<sim::Scene> scene_;
  static inline std::array<RgbdFrame, 2> a_, b_;
};

void expect_ok(const TrackingResult& r) {
  EXPECT_TRUE(r.ok()) << "lost: " << to_string(r.reason) << " inliers " << r.inliers << " fraction "
                      << r.inlier_fraction << " rmse " << r.geometric_rmse << " cond " << r.condition_number;
}

TEST_F(TrackerTest, RecoversKnownMotion) {
  const TrackingResult r = track({}, Pose::Identity());
  expect_ok(r);
  const auto e = pose_error(testing::typical_motion(), r.T_model_camera);
  EXPECT_LT(e.translation, 1e-3);
  EXPECT_LT(e.rotation_deg, 0.05);
  EXPECT_GT(r.inlier_fraction, 0.8);
  // Over the pixels that land on the model only: at least the fraction over all valid pixels.
  EXPECT_GE(r.overlap_agreement, r.inlier_fraction);
  EXPECT_GT(r.overlap_agreement, 0.9);
  EXPECT_LE(r.overlap_agreement, 1.0);
  EXPECT_LT(r.geometric_rmse, 2e-3);
  EXPECT_TRUE(r.information.isApprox(r.information.transpose()));
}

// Far or noisy depth gives frame normals that the fixed 20 deg gate rejects although the points lie on the
// model: here every level-0 frame normal is tilted by 30 deg (in a direction that varies from pixel to
// pixel). The fixed gate leaves too few inliers; the gate widened by the measured spread tracks as before
// (the point-to-plane residual uses the model's normals only).
TEST_F(TrackerTest, WidenedNormalGateTracksFramesWithNoisyNormals) {
  FramePyramid tilted = frame(false);
  cv::Mat& normals = tilted.levels[0].normals;
  for (int v = 0; v < normals.rows; ++v)
    for (int u = 0; u < normals.cols; ++u) {
      cv::Vec3f& n = normals.at<cv::Vec3f>(v, u);
      if (std::isnan(n[0])) continue;
      const Vec3 nn(n[0], n[1], n[2]);
      const Vec3 t = nn.unitOrthogonal();
      const double phi = 2.399963 * (v * normals.cols + u);  // golden-angle spiral of directions
      const Vec3 dir = std::cos(phi) * t + std::sin(phi) * nn.cross(t);
      const Vec3 tilt = std::cos(30.0 * kDeg) * nn + std::sin(30.0 * kDeg) * dir;
      n = cv::Vec3f(float(tilt.x()), float(tilt.y()), float(tilt.z()));
    }
  TrackerConfig fixed;
  fixed.widen_normal_gate = false;
  const TrackingResult lost = Tracker(fixed).track(model(false), tilted, Pose::Identity());
  EXPECT_FALSE(lost.ok());
  EXPECT_LT(lost.inlier_fraction, 0.1);
  EXPECT_FALSE(lost.widened_normal_gate);

  const TrackingResult r = Tracker(TrackerConfig{}).track(model(false), tilted, Pose::Identity());
  expect_ok(r);
  EXPECT_TRUE(r.widened_normal_gate);
  EXPECT_GT(r.inlier_fraction, 0.7);
  const auto e = pose_error(testing::typical_motion(), r.T_model_camera);
  EXPECT_LT(e.translation, 1e-3);
  EXPECT_LT(e.rotation_deg, 0.05);
  // The untouched frame keeps the fixed gate: level 0 ends with most pixels as inliers.
  EXPECT_FALSE(track({}, Pose::Identity()).widened_normal_gate);
}

TEST_F(TrackerTest, ConvergesFromFiveCentimetresThreeDegreesOff) {
  const Pose offset = make_pose({0.03, 0.03, -0.028}, {-0.5, 0.7, 0.4}, 3.0);  // |t| = 5.1 cm
  const TrackingResult r = track({}, testing::typical_motion() * offset);
  expect_ok(r);
  const auto e = pose_error(testing::typical_motion(), r.T_model_camera);
  EXPECT_LT(e.translation, 1e-3);
  EXPECT_LT(e.rotation_deg, 0.05);
}

// The frame's exposure changed (I_f = 0.7 I_m): photometric-only tracking with the brightness model finds
// the pose and the gain that undoes it (1 / 0.7).
TEST_F(TrackerTest, BrightnessGainUndoesAnExposureChange) {
  TrackerConfig config;
  config.geometric_weight = 0.0;
  config.photometric_weight = 1.0;
  config.iterations = {10, 10, 10, 10};
  config.photometric_affine = true;
  FramePyramid darker = frame(false);
  for (SurfaceImage& level : darker.levels) level.intensity = level.intensity * 0.7;
  const TrackingResult r = Tracker(config).track(model(false), darker, Pose::Identity());
  expect_ok(r);
  const auto e = pose_error(testing::typical_motion(), r.T_model_camera);
  EXPECT_LT(e.translation, 2e-3);
  EXPECT_LT(e.rotation_deg, 0.1);
  EXPECT_NEAR(r.photometric_gain, 1.0 / 0.7, 0.02);
  // The same exposure: the gain stays 1.
  EXPECT_NEAR(Tracker(config).track(model(false), frame(false), Pose::Identity()).photometric_gain, 1.0,
              0.01);
  // Without the model the changed exposure leaves a larger photometric residual.
  config.photometric_affine = false;
  const TrackingResult plain = Tracker(config).track(model(false), darker, Pose::Identity());
  EXPECT_DOUBLE_EQ(plain.photometric_gain, 1.0);
  EXPECT_GT(plain.photometric_rmse, 2.0 * r.photometric_rmse);
}

// Each term scaled by its own residual spread: from the 5 cm / 3 deg start, noisy frames track as well as
// with the fixed scales, and halving the image contrast (every photometric residual halved) keeps the terms'
// balance (the information's trace) where the fixed scales lose most of the photometric term's share.
TEST_F(TrackerTest, RobustTermScalesFollowTheResidualsNotTheirUnits) {
  TrackerConfig config;
  config.robust_term_scales = true;
  config.photometric_weight = 1.0;
  const Pose offset = make_pose({0.03, 0.03, -0.028}, {-0.5, 0.7, 0.4}, 3.0);
  const Pose guess = testing::typical_motion() * offset;
  const TrackingResult r = Tracker(config).track(model(true), frame(true), guess);
  expect_ok(r);
  const auto e = pose_error(testing::typical_motion(), r.T_model_camera);
  EXPECT_LT(e.translation, 5e-3);
  EXPECT_LT(e.rotation_deg, 0.3);

  SurfaceImage flat_model = model(true);
  flat_model.intensity = flat_model.intensity * 0.5;
  FramePyramid flat_frame = frame(true);
  for (SurfaceImage& level : flat_frame.levels) level.intensity = level.intensity * 0.5;
  const TrackingResult half = Tracker(config).track(flat_model, flat_frame, guess);
  expect_ok(half);
  EXPECT_LT(pose_error(r.T_model_camera, half.T_model_camera).translation, 5e-4);
  EXPECT_NEAR(half.information.trace() / r.information.trace(), 1.0, 0.1);  // measured 0.95

  config.robust_term_scales = false;
  const double fixed_ratio = Tracker(config).track(flat_model, flat_frame, guess).information.trace() /
                             Tracker(config).track(model(true), frame(true), guess).information.trace();
  EXPECT_LT(fixed_ratio, 0.6);  // measured 0.41
}

TEST_F(TrackerTest, GeometricOnlyConverges) {
  TrackerConfig config;
  config.photometric_weight = 0.0;
  const TrackingResult r = track(config, Pose::Identity());
  expect_ok(r);
  const auto e = pose_error(testing::typical_motion(), r.T_model_camera);
  EXPECT_LT(e.translation, 1e-3);
  EXPECT_LT(e.rotation_deg, 0.05);
  EXPECT_EQ(r.photometric_rmse, 0.0);
}

TEST_F(TrackerTest, PhotometricOnlyConverges) {
  TrackerConfig config;
  config.geometric_weight = 0.0;
  config.photometric_weight = 1.0;
  config.iterations = {10, 10, 10, 10};
  const TrackingResult r = track(config, Pose::Identity());
  expect_ok(r);
  const auto e = pose_error(testing::typical_motion(), r.T_model_camera);
  EXPECT_LT(e.translation, 2e-3);
  EXPECT_LT(e.rotation_deg, 0.1);
}

TEST_F(TrackerTest, NoisyFramesStayAccurate) {
  const TrackingResult r = track({}, Pose::Identity(), true);
  expect_ok(r);
  const auto e = pose_error(testing::typical_motion(), r.T_model_camera);
  EXPECT_LT(e.translation, 5e-3);
  EXPECT_LT(e.rotation_deg, 0.3);
}

TEST_F(TrackerTest, FrameWithoutDepthIsLostNoDepth) {
  const RgbdFrame& f = b_[0];
  const cv::Mat empty = cv::Mat::zeros(f.depth.size(), CV_32FC1);
  const FramePyramid pyramid = build_pyramid(empty, f.colour, testing::small_camera(), 3);
  const TrackingResult r = Tracker().track(model(false), pyramid, Pose::Identity());
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.reason, LostReason::NoDepth);
}

TEST_F(TrackerTest, SparseModelIsLostTooFewInliers) {
  SurfaceImage m = model(false);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < m.points.rows; ++v)
    for (int u = 0; u < m.points.cols; ++u)
      if (u % 10 != 0 || v % 10 != 0) {
        m.points.at<cv::Vec3f>(v, u) = cv::Vec3f(nan, nan, nan);
        m.normals.at<cv::Vec3f>(v, u) = cv::Vec3f(nan, nan, nan);
      }
  const TrackingResult r = Tracker().track(m, frame(false), Pose::Identity());
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.reason, LostReason::TooFewInliers) << to_string(r.reason);
}

TEST_F(TrackerTest, MisalignedModelIsNotReportedOk) {
  // A guess 25 cm / 20 deg off: wherever it ends, the tracker must not claim a good pose that is wrong.
  const Pose guess = testing::typical_motion() * make_pose({0.25, 0.0, 0.0}, {0.0, 1.0, 0.0}, 20.0);
  const TrackingResult r = track({}, guess);
  if (r.ok()) {
    const auto e = pose_error(testing::typical_motion(), r.T_model_camera);
    EXPECT_LT(e.translation, 0.01);
  }
  const TrackingResult wide = Tracker().track_wide(model(false), frame(false), guess, {});
  if (wide.ok()) {
    const auto e = pose_error(testing::typical_motion(), wide.T_model_camera);
    EXPECT_LT(e.translation, 0.01) << "the wide search claims a wrong pose";
  }
}

TEST_F(TrackerTest, RejectsTooShortPyramidAndBadConfig) {
  const RgbdFrame& f = b_[0];
  const FramePyramid one = build_pyramid(f.depth, f.colour, testing::small_camera(), 1);
  EXPECT_THROW(Tracker().track(model(false), one, Pose::Identity()), InputError);
  TrackerConfig bad;
  bad.geometric_weight = bad.photometric_weight = 0.0;
  EXPECT_THROW({ const Tracker t(bad); }, InputError);
  bad = {};
  bad.levels = 0;
  EXPECT_THROW({ const Tracker t(bad); }, InputError);
  bad = {};
  bad.inverse_depth_power = -1.0;
  EXPECT_THROW({ const Tracker t(bad); }, InputError);
  bad = {};
  bad.photometric_inverse_depth_power = std::nan("");
  EXPECT_THROW({ const Tracker t(bad); }, InputError);
}

// A fast camera: the guess is 15 cm / 8 deg off, beyond the plain tracker's basin (checked first, so that
// the test shows what the search adds); the wider coarse search finds the pose.
TEST_F(TrackerTest, WideSearchConvergesWhereThePlainTrackerDoesNot) {
  const Pose guess = testing::typical_motion() * make_pose({0.15, 0.0, 0.0}, {0.0, 1.0, 0.0}, 8.0);
  const TrackingResult plain = track({}, guess);
  ASSERT_FALSE(plain.ok() && pose_error(testing::typical_motion(), plain.T_model_camera).translation < 0.01)
      << "the plain tracker converges from this guess: the test no longer shows the wide search";
  const TrackingResult wide = Tracker().track_wide(model(false), frame(false), guess, WideSearchConfig{});
  expect_ok(wide);
  const auto e = pose_error(testing::typical_motion(), wide.T_model_camera);
  EXPECT_LT(e.translation, 1e-3);
  EXPECT_LT(e.rotation_deg, 0.05);
}

TEST_F(TrackerTest, WideSearchFromAGoodGuessAgreesWithTrack) {
  const TrackingResult plain = track({}, Pose::Identity());
  const TrackingResult wide = Tracker().track_wide(model(false), frame(false), Pose::Identity(), {});
  expect_ok(wide);
  const auto e = pose_error(plain.T_model_camera, wide.T_model_camera);
  EXPECT_LT(e.translation, 1e-4);
  EXPECT_LT(e.rotation_deg, 0.01);
}

// A config built in code is refused by the tracker with the bound its field declares
// (odometry/tracker_fields.hpp); only the iterations of the levels used are checked.
TEST(TrackerConfig, TheTrackerRefusesAConfigOutOfItsFieldsBounds) {
  TrackerConfig c;
  c.huber_geometric = 0.0;
  EXPECT_INPUT_ERROR(Tracker{c}, "odometry tracker config: huber_geometric must be positive (got 0)");
  c = {};
  c.iterations[2] = 0;
  EXPECT_INPUT_ERROR(Tracker{c}, "odometry tracker config: iterations[2] must be at least 1 (got 0)");
  c.levels = 2;
  EXPECT_NO_THROW(Tracker{c});
  c = {};
  c.residual_scale.huber_k = -1.0;  // pipeline.experimental.residual_scale
  EXPECT_INPUT_ERROR(Tracker{c}, "odometry tracker config.residual_scale: huber_k must be positive (got -1)");
}

TEST_F(TrackerTest, WideSearchRejectsBadConfig) {
  WideSearchConfig bad;
  bad.rings = 0;
  EXPECT_THROW(Tracker().track_wide(model(false), frame(false), Pose::Identity(), bad), InputError);
  bad = {};
  bad.gate_factor = 0.5;
  EXPECT_THROW(bad.validate(), InputError);
  bad = {};
  bad.translation_step = std::nan("");
  EXPECT_THROW(bad.validate(), InputError);
}

/// Two results of one problem: the same pose and figures up to the rounding of the normal equations' sums
/// (tbb::parallel_reduce joins the rows in no fixed order, so two calls differ in the last bits).
void expect_same(const TrackingResult& a, const TrackingResult& b) {
  EXPECT_LT((a.T_model_camera.matrix() - b.T_model_camera.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(a.state, b.state);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_NEAR(a.geometric_rmse, b.geometric_rmse, 1e-12);
  EXPECT_NEAR(a.photometric_rmse, b.photometric_rmse, 1e-12);
  EXPECT_LT((a.information - b.information).cwiseAbs().maxCoeff(),
            1e-9 * b.information.cwiseAbs().maxCoeff());
}

TEST_F(TrackerTest, APreparedModelServesSeveralFramesAsItsImageWould) {
  TrackerConfig geometric;
  geometric.photometric_weight = 0.0;
  const Pose off = make_pose({0.01, -0.005, 0.0}, {0.0, 1.0, 0.0}, 1.0);
  for (const TrackerConfig& config : {TrackerConfig{}, geometric}) {
    const Tracker tracker(config);
    const PreparedModel prepared = tracker.prepare(model(false));
    ASSERT_FALSE(prepared.empty());
    // The same prepared model, frame after frame (clean, noisy, clean again), guess after guess.
    for (const bool noisy : {false, true, false})
      for (const Pose& guess : {Pose::Identity(), off}) {
        const TrackingResult fresh = tracker.track(model(false), frame(noisy), guess);
        expect_same(tracker.track(prepared, frame(noisy), guess), fresh);
        expect_ok(fresh);
      }
    expect_same(tracker.track_wide(prepared, frame(false), off, {}),
                tracker.track_wide(model(false), frame(false), off, {}));
  }
  EXPECT_TRUE(PreparedModel().empty());
}

/// A textured flat wall seen straight on: translation in the wall's plane and rotation about its normal are
/// invisible to ICP.
class FlatWallTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::array<sim::Material, 6> walls;
    sim::Material m;
    m.frequency = 4.0f;
    walls.fill(m);
    const sim::Scene scene(sim::Room{}, walls);
    const Pose T_a = sim::camera_pose({0.7, 0.3, 1.4}, 0.0, 0.0);  // the wall x = 3 at 2.3 m fills the view
    a_ = sim::render_frame(scene, testing::small_camera(), T_a, false, 1);
    b_ = sim::render_frame(scene, testing::small_camera(), T_a * motion(), false, 2);
  }
  static Pose motion() { return make_pose({0.01, 0.005, 0.0}, {0.0, 0.0, 1.0}, 0.5); }
  static TrackingResult track(const TrackerConfig& config) {
    const SurfaceImage model = surface_from_depth(a_.depth, a_.colour, testing::small_camera());
    return Tracker(config).track(model, build_pyramid(b_.depth, b_.colour, testing::small_camera(), 3),
                                 Pose::Identity());
  }
  static inline RgbdFrame a_, b_;
};

TEST_F(FlatWallTest, GeometricOnlyIsIllConditioned) {
  TrackerConfig config;
  config.photometric_weight = 0.0;
  const TrackingResult r = track(config);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.reason, LostReason::IllConditioned) << to_string(r.reason) << " cond " << r.condition_number;
}

TEST_F(FlatWallTest, PhotometricTermMakesItTrackable) {
  const TrackingResult r = track({});
  expect_ok(r);
  const auto e = pose_error(motion(), r.T_model_camera);
  EXPECT_LT(e.translation, 2e-3);
  EXPECT_LT(e.rotation_deg, 0.1);
}

}  // namespace
}  // namespace fdslam::odometry
