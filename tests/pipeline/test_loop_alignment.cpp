// Dense loop constraints: a keyframe near an older sub-map is aligned to it and the constraint recovers the
// true relative pose from perturbed poses; far keyframes, the previous sub-map and a disabled config give
// none. Synthetic scene, exact ground truth, 320x240.
#include <gtest/gtest.h>

#include <cmath>

#include "fdslam/core/se3.hpp"
#include "fdslam/pipeline/loop_alignment.hpp"
#include "fdslam/sim/render.hpp"
#include "fdslam/sim/scene.hpp"
#include "fdslam/sim/trajectory.hpp"

namespace fdslam::pipeline {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct LoopScene {
  sim::SynthConfig config;
  sim::Scene scene = sim::make_default_scene(1);
  std::vector<Pose> poses;
  map::TsdfConfig tsdf;
  LoopScene() {
    config.width = 320;
    config.height = 240;
    poses = sim::trajectory(config);
    tsdf.voxel_size = 0.02;
    tsdf.truncation = 0.08;
  }
  PinholeCamera camera() const { return config.camera(); }
  RgbdFrame frame(const Pose& T_world_camera) const {
    return sim::render_frame(scene, camera(), T_world_camera, /*noise=*/false, 7);
  }
  /// A sub-map anchored at poses[first] holding frames first..first+count-1, kept compact (the alignment
  /// pins what it reads).
  std::shared_ptr<const map::VolumeHandle> submap(std::size_t first, std::size_t count) const {
    map::TsdfVolume volume(tsdf);
    for (std::size_t i = first; i < first + count; ++i)
      volume.integrate(frame(poses[i]), camera(), poses[first].inverse() * poses[i]);
    auto handle = std::make_shared<map::VolumeHandle>(std::move(volume));
    handle->compact();
    return handle;
  }
  odometry::FramePyramid pyramid(const Pose& T_world_camera, const AlignmentVerifier& verifier) const {
    const RgbdFrame f = frame(T_world_camera);
    return odometry::build_pyramid(f.depth, f.colour, camera(), verifier.tracker().config().levels);
  }
};

/// The accepted candidates as constraints {from, to, T_from_to}.
std::vector<backend::RelativePoseConstraint> accepted(const std::vector<LoopCandidate>& tried) {
  std::vector<backend::RelativePoseConstraint> out;
  for (const LoopCandidate& c : tried)
    if (c.accepted) out.push_back({c.candidate, c.submap, c.T_candidate_submap, 0.005, 0.002});
  return out;
}

/// Keyframe k's pyramid and the sub-maps' volumes, sub-map j anchored at poses[first[j]].
struct Views {
  const LoopScene& s;
  const AlignmentVerifier& verifier;
  odometry::FramePyramid keyframe;
  VolumeHandles volumes;
  std::vector<std::size_t> first;
  DenseLoopViews get() const {
    return {keyframe, volumes, [this](int j) { return s.pyramid(s.poses[first[std::size_t(j)]], verifier); }};
  }
};

Pose perturbed(const Pose& T, double metres, double degrees) {
  Pose d = Pose::Identity();
  d.linear() = Eigen::AngleAxisd(degrees * kPi / 180.0, Vec3(0.3, 1.0, -0.2).normalized()).toRotationMatrix();
  d.translation() = Vec3(metres, -0.5 * metres, 0.7 * metres);
  return T * d;
}

TEST(LoopAlignment, RecoversTheRelativePoseToANearbyOlderSubmap) {
  const LoopScene s;
  const AlignmentVerifier verifier({}, s.camera());
  const auto v0 = s.submap(0, 10), v1 = s.submap(10, 1);
  // Keyframe 2 revisits sub-map 0's view from 6 frames in (a few cm and degrees away from its keyframe).
  const Pose T_world_kf2 = s.poses[6];
  const std::vector<Pose> estimate = {s.poses[0], s.poses[10], perturbed(T_world_kf2, 0.03, 2.0)};
  const Views views{s, verifier, s.pyramid(T_world_kf2, verifier), {v0, v1, s.submap(6, 1)}, {0, 10, 6}};
  const auto constraints =
      accepted(align_to_older_submaps(2, false, views.get(), estimate, verifier, LoopAlignmentConfig{}));
  ASSERT_EQ(constraints.size(), 1u);
  const auto& c = constraints[0];
  EXPECT_EQ(c.from, 0);
  EXPECT_EQ(c.to, 2);
  const Pose error = (s.poses[0].inverse() * T_world_kf2).inverse() * c.T_from_to;
  EXPECT_LT(error.translation().norm(), 0.003) << "the 3 cm perturbation is corrected";
  EXPECT_LT(rotation_angle(error.linear()) * 180.0 / kPi, 0.2);
}

// A keyframe that started lost has only a guess for its link to the previous sub-map: aligning to that
// sub-map relocalises it (here 5 cm / 3 deg off).
TEST(LoopAlignment, ALostKeyframeIsRelocalisedAgainstThePreviousSubmap) {
  const LoopScene s;
  const AlignmentVerifier verifier({}, s.camera());
  const auto v0 = s.submap(0, 5);
  const Views views{s, verifier, s.pyramid(s.poses[3], verifier), {v0, s.submap(3, 1)}, {0, 3}};
  const auto constraints = accepted(align_to_older_submaps(
      1, /*started_lost=*/true, views.get(), {s.poses[0], perturbed(s.poses[3], 0.05, 3.0)}, verifier, {}));
  ASSERT_EQ(constraints.size(), 1u);
  EXPECT_EQ(constraints[0].from, 0);
  const Pose error = (s.poses[0].inverse() * s.poses[3]).inverse() * constraints[0].T_from_to;
  EXPECT_LT(error.translation().norm(), 0.003);
  EXPECT_LT(rotation_angle(error.linear()) * 180.0 / kPi, 0.2);
}

TEST(LoopAlignment, FarOrPreviousOrDisabledGivesNone) {
  const LoopScene s;
  const AlignmentVerifier verifier({}, s.camera());
  const auto v0 = s.submap(0, 5), v1 = s.submap(5, 5);
  const auto v2 = s.submap(3, 1);
  const Views views{s, verifier, s.pyramid(s.poses[3], verifier), {v0, v1, v2}, {0, 5, 3}};
  std::vector<Pose> estimate = {s.poses[0], s.poses[5], s.poses[3]};
  LoopAlignmentConfig config;
  config.enabled = false;
  EXPECT_TRUE(align_to_older_submaps(2, false, views.get(), estimate, verifier, config).empty());
  // For keyframe 1 the only older sub-map is the previous one, which the odometry links: no candidate.
  const Views first{s, verifier, s.pyramid(s.poses[3], verifier), {v0, v2}, {0, 3}};
  EXPECT_TRUE(align_to_older_submaps(1, false, first.get(), {s.poses[0], s.poses[3]}, verifier,
                                     LoopAlignmentConfig{})
                  .empty());
  // Keyframe 2 placed 3 m away from sub-map 0: not a candidate.
  estimate[2].translation() += Vec3(3.0, 0.0, 0.0);
  EXPECT_TRUE(align_to_older_submaps(2, false, views.get(), estimate, verifier, LoopAlignmentConfig{}).empty());
}

TEST(LoopAlignment, AViewOfSomethingElseIsRejected) {
  const LoopScene s;
  const AlignmentVerifier verifier({}, s.camera());
  const auto v0 = s.submap(0, 5), v1 = s.submap(5, 1);
  // The keyframe looks the other way from sub-map 0's position: the estimate claims it sees sub-map 0's view.
  Pose turned = s.poses[0];
  turned.linear() = turned.linear() * Eigen::AngleAxisd(kPi, Vec3::UnitY()).toRotationMatrix();
  const std::vector<Pose> estimate = {s.poses[0], s.poses[5], s.poses[0]};
  LoopAlignmentConfig config;
  config.max_angle_deg = 180.0;
  const Views views{s, verifier, s.pyramid(turned, verifier), {v0, v1, s.submap(0, 1)}, {0, 5, 0}};
  EXPECT_TRUE(accepted(align_to_older_submaps(2, false, views.get(), estimate, verifier, config)).empty());
}

}  // namespace
}  // namespace fdslam::pipeline
