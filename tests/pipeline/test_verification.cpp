// verify_alignment, the one check of loops and relocalisations: a view near its true pose in a sub-map is
// aligned to it and accepted; the gate is the inlier fraction asked; a view of something else is not
// accepted; the verifier's normal gate is never widened. Synthetic loop, exact ground truth, 320x240.
#include <gtest/gtest.h>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/pipeline/verification.hpp"
#include "stage_scene.hpp"

namespace fdslam::pipeline {
namespace {

constexpr double kPi = 3.14159265358979323846;

Pose perturbed(const Pose& T, double metres, double degrees) {
  Pose d = Pose::Identity();
  d.linear() = Eigen::AngleAxisd(degrees * kPi / 180.0, Vec3(0.3, 1.0, -0.2).normalized()).toRotationMatrix();
  d.translation() = Vec3(metres, -0.5 * metres, 0.7 * metres);
  return T * d;
}

odometry::FramePyramid view_of(const StageScene& s, const AlignmentVerifier& v, std::size_t i) {
  const RgbdFrame f = s.seq.frame(i);
  return odometry::build_pyramid(f.depth, f.colour, s.seq.camera(), v.tracker().config().levels);
}

TEST(Verification, AViewNearItsTruePoseIsAlignedAndAccepted) {
  const StageScene s;
  const AlignmentVerifier verifier({}, s.seq.camera());
  const auto volume = s.submap(0, 10);
  SurfaceImage scratch;
  const AlignmentCheck check = verifier.verify_alignment(*volume, perturbed(s.T_a_b(0, 6), 0.03, 2.0),
                                                         view_of(s, verifier, 6), scratch);
  EXPECT_TRUE(check.tracked);
  EXPECT_TRUE(check.accepted);
  EXPECT_GT(check.inlier_fraction, 0.3);
  const PoseError error = pose_error(s.T_a_b(0, 6), check.T_target_view);
  EXPECT_LT(error.translation, 0.003) << "the 3 cm perturbation is corrected";
  EXPECT_LT(error.rotation_deg, 0.2);
}

// The same alignment is refused when the asked fraction is above what it matched, and nothing else
// changes: the gate is the inlier fraction, not the tracker. (The tracker's parallel sums are not
// bit-repeatable, hence the margins.)
TEST(Verification, TheGateIsTheInlierFractionAsked) {
  const StageScene s;
  const AlignmentVerifier verifier({}, s.seq.camera());
  const auto volume = s.submap(0, 10);
  const odometry::FramePyramid view = view_of(s, verifier, 6);
  const Pose guess = perturbed(s.T_a_b(0, 6), 0.03, 2.0);
  SurfaceImage scratch;
  const AlignmentCheck loose = verifier.verify_alignment(*volume, guess, view, scratch);
  ASSERT_TRUE(loose.accepted);
  VerificationConfig above;
  above.min_inlier_fraction = loose.inlier_fraction + 0.01;
  const AlignmentCheck strict =
      AlignmentVerifier({}, s.seq.camera(), above).verify_alignment(*volume, guess, view, scratch);
  EXPECT_TRUE(strict.tracked);
  EXPECT_FALSE(strict.accepted);
  EXPECT_NEAR(strict.inlier_fraction, loose.inlier_fraction, 1e-3);
  EXPECT_LT((strict.T_target_view.matrix() - loose.T_target_view.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  VerificationConfig below;
  below.min_inlier_fraction = loose.inlier_fraction - 0.01;
  EXPECT_TRUE(
      AlignmentVerifier({}, s.seq.camera(), below).verify_alignment(*volume, guess, view, scratch).accepted);
}

// Two alignments of one pair agree when T_a_b * T_b_a is within the agreement thresholds; thresholds that
// cannot work are refused.
TEST(Verification, AlignmentsAgreeWithinTheThresholdsAndBadThresholdsAreRefused) {
  const AlignmentVerifier verifier({}, PinholeCamera{});
  Pose T_a_b = Pose::Identity();
  T_a_b.translation() = Vec3(0.5, 0.1, 0.0);
  Pose T_b_a = T_a_b.inverse();
  EXPECT_TRUE(verifier.agree(T_a_b, T_b_a));
  T_b_a.translation() += Vec3(0.02, 0.0, 0.0);
  EXPECT_TRUE(verifier.agree(T_a_b, T_b_a)) << "2 cm of 3";
  T_b_a.translation() += Vec3(0.02, 0.0, 0.0);
  EXPECT_FALSE(verifier.agree(T_a_b, T_b_a)) << "4 cm of 3";
  VerificationConfig c;
  c.min_inlier_fraction = 1.5;
  EXPECT_THROW(AlignmentVerifier({}, PinholeCamera{}, c), InputError);
  c = {};
  c.agree_rotation_deg = 0.0;
  EXPECT_THROW(AlignmentVerifier({}, PinholeCamera{}, c), InputError);
}

// The view is claimed to see sub-map 0 from its keyframe, but looks the other way.
TEST(Verification, AViewOfSomethingElseIsNotAccepted) {
  const StageScene s;
  const AlignmentVerifier verifier({}, s.seq.camera());
  const auto volume = s.submap(0, 5);
  Pose turned = s.seq.poses[0];
  turned.linear() = turned.linear() * Eigen::AngleAxisd(kPi, Vec3::UnitY()).toRotationMatrix();
  const RgbdFrame f = sim::render_frame(s.seq.scene, s.seq.camera(), turned, false, 7);
  const odometry::FramePyramid view =
      odometry::build_pyramid(f.depth, f.colour, s.seq.camera(), verifier.tracker().config().levels);
  SurfaceImage scratch;
  EXPECT_FALSE(verifier.verify_alignment(*volume, Pose::Identity(), view, scratch).accepted);
}

// A gate widened to what matches would also let a wrong alignment pass: the verifier keeps it fixed
// whatever the front-end's tracker does, and builds keyframe views at its model camera's resolution.
TEST(Verification, TheVerifierKeepsItsNormalGateFixedAndViewsAtTheModelResolution) {
  const StageScene s;
  odometry::TrackerConfig c;
  c.widen_normal_gate = true;
  const AlignmentVerifier verifier(c, s.seq.camera().scaled(0.5));
  EXPECT_FALSE(verifier.tracker().config().widen_normal_gate);
  const RgbdFrame f = s.seq.frame(0);
  const Keyframe kf{0, 0.0, std::make_shared<KeyframeImages>(f.colour, f.depth)};
  const odometry::FramePyramid view = verifier.keyframe_pyramid(kf, s.seq.camera());
  ASSERT_EQ(view.levels.size(), std::size_t(c.levels));
  EXPECT_EQ(view.levels[0].points.cols, s.seq.camera().width / 2);
  EXPECT_EQ(view.levels[0].points.rows, s.seq.camera().height / 2);
}

/// Sub-maps A (frames 0-9, keyed at 0) and B (frames 6-15, keyed at 6) of the synthetic loop, their
/// keyframes' pyramids, and the second look at a pose of B's keyframe in A.
struct SecondLook {
  const StageScene s;
  const AlignmentVerifier verifier{{}, s.seq.camera()};
  const std::shared_ptr<map::VolumeHandle> a = s.submap(0, 10), b = s.submap(6, 10);
  const odometry::FramePyramid kf_a = view_of(s, verifier, 0), kf_b = view_of(s, verifier, 6);
  /// A well-conditioned information (sigmas ~1 mm, ~0.03 deg).
  const Eigen::Matrix<double, 6, 6> information = 1e6 * Eigen::Matrix<double, 6, 6>::Identity();

  AlignmentScores at(const Pose& T_a_b, bool both_ways = true) const {
    SurfaceImage scratch;
    const CounterEvidence other{[this] { return kf_a; }, both_ways ? b.get() : nullptr};
    return verifier.second_look(*a, T_a_b, kf_b, information, scratch, other);
  }
};

// At the true pose the two sub-maps agree and nothing lies in the other's free space; moved 0.2 m toward
// B's camera, or turned 10 degrees, or given the pose of a place across the room, one of the free-space
// tests fails. (No tracking here: the scores of the pose given.)
TEST(Verification, TheSecondLookPassesTheTruePoseAndFailsShiftedRotatedAndWrongPlaces) {
  const SecondLook t;
  const Pose truth = t.s.T_a_b(0, 6);
  const AlignmentScores right = t.at(truth);
  std::cout << "true pose: overlap " << right.overlap << ", agreement " << right.agreement << ", free space "
            << right.free_space_violation << ", volume " << right.volume_violation << ", sigmas "
            << right.sigma_translation << " m " << right.sigma_rotation_deg << " deg\n";
  EXPECT_EQ(right.directions, 2);
  EXPECT_TRUE(right.failed.empty()) << right.failed;
  EXPECT_LT(right.free_space_violation, 0.02);
  EXPECT_LT(right.volume_violation, 0.02);
  EXPECT_GT(right.agreement, 0.8);

  Pose toward = truth;  // B's keyframe 0.2 m closer to what it sees (its camera's +z)
  toward.translation() += truth.rotation() * Vec3(0.0, 0.0, 0.2);
  Pose away = truth;
  away.translation() -= truth.rotation() * Vec3(0.0, 0.0, 0.2);
  Pose turned = truth;
  turned.linear() = truth.rotation() * Eigen::AngleAxisd(10.0 * kPi / 180.0, Vec3::UnitY()).toRotationMatrix();
  const Pose across = t.s.T_a_b(0, t.s.seq.poses.size() / 2);  // the pose of a frame half a loop away
  for (const auto& [name, T] : {std::pair{"0.2 m toward", toward}, std::pair{"0.2 m away", away},
                                std::pair{"turned 10 deg", turned}, std::pair{"across the room", across}}) {
    const AlignmentScores wrong = t.at(T);
    std::cout << name << ": free space " << wrong.free_space_violation << ", volume " << wrong.volume_violation
              << ", agreement " << wrong.agreement << " -> " << wrong.failed << "\n";
    EXPECT_FALSE(wrong.failed.empty()) << name;
  }
  // One way only (no volume of the view's own sub-map) the shift is seen as well, from the target's side.
  EXPECT_FALSE(t.at(toward, false).failed.empty());
}

/// `view` with the points of `pixel(u, v)` moved `metres(z)` toward its camera, along their rays (a copy:
/// the pyramid's images are shared).
template <class Metres, class Pick>
odometry::FramePyramid pulled(const odometry::FramePyramid& view, Metres metres, Pick pixel) {
  odometry::FramePyramid out = view;
  cv::Mat points = view.levels.front().points.clone();
  for (int v = 0; v < points.rows; ++v)
    for (int u = 0; u < points.cols; ++u) {
      cv::Vec3f& p = points.at<cv::Vec3f>(v, u);
      if (std::isnan(p[0]) || !pixel(u, v)) continue;
      p *= static_cast<float>(1.0 - metres(p[2]) / cv::norm(p));
    }
  out.levels.front().points = points;
  return out;
}

// Depth noise within the sensor's margin along the view's rays (0.9 margin(z) toward the camera, past the
// 3 cm truncation) is not a violation, nor are mixed pixels at depth edges (a checkerboard pulled 0.5 m
// out of a quarter of the image: every pixel of it is at an edge); a solid patch of that quarter pulled
// 0.5 m is surface in the other side's free space.
TEST(Verification, DepthNoiseAndMixedPixelsAreNotViolationsButASurfaceInTheAirIs) {
  const SecondLook t;
  const Pose truth = t.s.T_a_b(0, 6);
  const int cols = t.kf_b.levels.front().points.cols;
  const auto scores = [&](const odometry::FramePyramid& view) {
    SurfaceImage scratch;
    return t.verifier.second_look(*t.a, truth, view, t.information, scratch, {[&] { return t.kf_a; }, t.b.get()});
  };
  const auto quarter = [cols](int u, int) { return u < cols / 4; };
  const VerificationConfig& c = t.verifier.config();
  const auto noise = [&c](float z) { return 0.9 * c.free_space_margin_at(double(z)); };
  const auto far = [](float) { return 0.5; };
  // Every third pixel of every third row: a sparse, noisy subset whose 4-neighbours are all on the surface.
  const AlignmentScores noisy = scores(pulled(t.kf_b, noise, [](int u, int v) { return u % 3 == 0 && v % 3 == 0; }));
  const AlignmentScores mixed =
      scores(pulled(t.kf_b, far, [&](int u, int v) { return quarter(u, v) && (u + v) % 2 == 0; }));
  const AlignmentScores in_air = scores(pulled(t.kf_b, far, quarter));
  std::cout << "noise: free space " << noisy.free_space_violation << ", volume " << noisy.volume_violation
            << "; mixed pixels: " << mixed.free_space_violation << ", " << mixed.volume_violation
            << "; surface in the air: " << in_air.free_space_violation << ", " << in_air.volume_violation << "\n";
  EXPECT_TRUE(noisy.failed.empty()) << noisy.failed;
  EXPECT_LT(noisy.volume_violation, 0.005);  // without the shift along the ray: 0.016 (Eq. 4)
  EXPECT_TRUE(mixed.failed.empty()) << mixed.failed;
  EXPECT_LT(mixed.free_space_violation, 0.02);
  EXPECT_FALSE(in_air.failed.empty());
  EXPECT_GT(std::max(in_air.free_space_violation, in_air.volume_violation), 0.1);
}

// A pose that puts the view behind the target's keyframe camera: nothing of it is seen from there, so no
// free space can contradict it, and it is not confirmed either.
TEST(Verification, ACandidateTheKeyframeDoesNotSeeFails) {
  const SecondLook t;
  Pose behind = t.s.T_a_b(0, 0);
  behind.linear() = behind.rotation() * Eigen::AngleAxisd(kPi, Vec3::UnitY()).toRotationMatrix();
  const AlignmentScores s = t.at(behind, false);
  EXPECT_LT(s.free_space_violation, 0.0);
  EXPECT_EQ(s.failed, "not seen by the keyframe");
}

// A wall sliding along a wall: an information with no translation along one axis is degenerate.
TEST(Verification, ADegenerateAlignmentIsNotConfirmed) {
  const SecondLook t;
  Eigen::Matrix<double, 6, 6> sliding = t.information;
  sliding(0, 0) = 0.0;  // nothing constrains x
  SurfaceImage scratch;
  const AlignmentScores s = t.verifier.second_look(*t.a, t.s.T_a_b(0, 6), t.kf_b, sliding, scratch,
                                                   {[&] { return t.kf_a; }, t.b.get()});
  EXPECT_EQ(s.failed, "degenerate");
  EXPECT_FALSE(std::isfinite(s.sigma_translation) && s.sigma_translation < 1.0);
}

}  // namespace
}  // namespace fdslam::pipeline
