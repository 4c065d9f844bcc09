#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/eval/trajectory_error.hpp"
#include "fdslam/pipeline/system.hpp"
#include "fdslam/sim/random_scene.hpp"
#include "fdslam/sim/render.hpp"
#include "fdslam/sim/scene.hpp"
#include "fdslam/sim/trajectory.hpp"
#include "synthetic_sequence.hpp"
#include "test_data.hpp"

namespace fdslam::pipeline {
namespace {

std::vector<io::StampedPose> ground_truth(const SyntheticSequence& seq, std::size_t n) {
  std::vector<io::StampedPose> gt;
  for (std::size_t i = 0; i < n; ++i) gt.push_back({SyntheticSequence::timestamp(i), seq.poses[i]});
  return gt;
}

/// The kidnap: every 2nd frame of 0-119, then of 480-599.
std::vector<std::size_t> kidnap_frames() {
  std::vector<std::size_t> frames;
  for (std::size_t i = 0; i < 120; i += 2) frames.push_back(i);
  for (std::size_t i = 480; i < 600; i += 2) frames.push_back(i);
  return frames;
}

TEST(System, TracksTheSyntheticLoopStartWithoutLosingFrames) {
  const SyntheticSequence seq(/*noise=*/false);
  System system(small_config(), seq.camera());
  const std::size_t n = 90;
  for (std::size_t i = 0; i < n; ++i) system.process(seq.frame(i));
  EXPECT_EQ(system.frames().size(), n);
  EXPECT_EQ(system.lost_frames(), 0u);
  const auto ate = eval::evaluate_ate(ground_truth(seq, n), system.trajectory());
  EXPECT_LT(ate.translation.rmse, 0.01) << "ATE over the first " << n << " noise-free frames";
  // 90 frames at ~1.6 cm/frame move ~1.4 m: the 0.5 m threshold must have started new sub-maps.
  EXPECT_GE(system.submaps().size(), 2u);
  for (const auto& f : system.frames()) EXPECT_LT(f.submap, static_cast<int>(system.submaps().size()));
}

// pipeline.model_refresh: a model serves at most max_frames frames, and only while the camera stays near the
// pose it was rendered at; tracking against the older model stays accurate on the slow synthetic loop.
TEST(System, TheModelIsRayCastAgainAtTheRefreshLimits) {
  const SyntheticSequence seq(/*noise=*/false);
  const std::size_t n = 60;
  const auto run = [&](int max_frames, double max_translation) {
    PipelineConfig c = small_config();
    c.use_backend = false;
    c.model_refresh.max_frames = max_frames;
    c.model_refresh.max_translation = max_translation;
    c.model_refresh.max_rotation_deg = 90.0;
    System system(c, seq.camera());
    for (std::size_t i = 0; i < n; ++i) system.process(seq.frame(i));
    EXPECT_EQ(system.lost_frames(), 0u) << "max_frames " << max_frames;
    std::vector<bool> raycast;
    for (const FrameRecord& f : system.frames()) raycast.push_back(f.model_raycasts > 0);
    const double ate = eval::evaluate_ate(ground_truth(seq, n), system.trajectory()).translation.rmse;
    return std::make_pair(raycast, ate);
  };
  const auto [every, ate_every] = run(1, 1.0);
  EXPECT_EQ(std::count(every.begin(), every.end(), true), static_cast<long>(n)) << "max_frames 1";
  const auto [third, ate_third] = run(3, 1.0);
  ASSERT_TRUE(third.front()) << "the map's first frame renders the model";
  std::size_t skipped_in_a_row = 0, raycasts = 0;
  for (std::size_t i = 0; i < n; ++i) {
    skipped_in_a_row = third[i] ? 0 : skipped_in_a_row + 1;
    raycasts += third[i];
    EXPECT_LE(skipped_in_a_row, 2u) << "frame " << i << ": a model served more than 3 frames";
  }
  EXPECT_LE(raycasts, n / 3 + 2) << "ray-cast more often than max_frames asks";
  // The camera moves ~1.6 cm a frame: a 1 cm limit renders after every frame whatever max_frames says.
  const auto [near, ate_near] = run(3, 0.01);
  EXPECT_EQ(std::count(near.begin(), near.end(), true), static_cast<long>(n)) << "max_translation 1 cm";
  std::cout << "ATE over " << n << " frames: model every frame " << ate_every << " m, every third "
            << ate_third << " m (" << raycasts << " ray-casts)\n";
  EXPECT_LT(ate_third, std::max(1.5 * ate_every, ate_every + 0.002));
  EXPECT_NEAR(ate_near, ate_every, 1e-6) << "the same ray-casts must give the same trajectory";
}

// In a hand-over the previous sub-map's model is used while it covers the frame; where it does not, the
// active sub-map's is ray-cast as well, and the frame's record counts both.
TEST(System, AHandOverThatFallsShortCountsBothRayCasts) {
  const SyntheticSequence seq(/*noise=*/false);
  const std::size_t n = 40;
  const auto run = [&](double min_coverage) {
    PipelineConfig c = small_config();
    c.use_backend = false;
    c.submaps.max_translation = 0.3;  // a new sub-map every ~19 frames (~1.6 cm a frame)
    c.submaps.handover_min_coverage = min_coverage;
    System system(c, seq.camera());
    for (std::size_t i = 0; i < n; ++i) system.process(seq.frame(i));
    EXPECT_EQ(system.lost_frames(), 0u);
    EXPECT_GE(system.submaps().size(), 2u);
    std::size_t twice = 0;
    for (const FrameRecord& f : system.frames()) {
      EXPECT_LE(f.model_raycasts, 2) << "frame " << f.index;
      twice += f.model_raycasts == 2;
    }
    return twice;
  };
  EXPECT_EQ(run(0.0), 0u) << "a previous sub-map that covers the frame needs no second ray-cast";
  EXPECT_GT(run(1.0), 0u) << "no previous sub-map falls short of the whole frame";
}

// A frame tracked again from the ORB pose has had its model ray-cast at that pose: the buffer no longer holds
// the render the next frame could have reused, so it is ray-cast anew after the frame.
TEST(System, AFrameTrackedFromTheFeaturePoseRendersTheModelAgain) {
  const SyntheticSequence seq(/*noise=*/false);
  const std::size_t stride = 12, n = 30;
  PipelineConfig c = small_config();
  c.use_backend = false;
  c.model_refresh.max_frames = 4;
  c.model_refresh.max_translation = 10.0;
  c.model_refresh.max_rotation_deg = 180.0;
  System system(c, seq.camera());
  for (std::size_t k = 0; k < n; ++k) system.process(seq.frame(k * stride));
  std::size_t retried = 0;
  for (const FrameRecord& f : system.frames())
    if (f.feature_guess) {
      ++retried;
      EXPECT_GT(f.model_raycasts, 0) << "frame " << f.index;
    }
  EXPECT_GT(retried, 0u) << "the fast camera must need the feature pose";
}

// A fast camera: every 12th frame of the synthetic loop (~20 cm and several degrees a frame). The dense
// tracker alone loses or mis-tracks frames from the constant-velocity guess; checked against the ORB +
// RANSAC pose from the previous frame, every frame is tracked and the trajectory stays accurate.
TEST(System, AFastCameraIsTrackedFromTheFeaturePose) {
  const SyntheticSequence seq(/*noise=*/false);
  const std::size_t stride = 12, n = 40;
  std::vector<io::StampedPose> gt;
  for (std::size_t k = 0; k < n; ++k) gt.push_back({1.0 + double(k * stride) / 30.0, seq.poses[k * stride]});
  double ate[2] = {0.0, 0.0};
  std::size_t lost[2] = {0, 0}, checked = 0, retried = 0;
  for (const bool recovery : {false, true}) {
    PipelineConfig c = small_config();
    c.use_backend = false;
    c.recovery.enabled = recovery;
    System system(c, seq.camera());
    for (std::size_t k = 0; k < n; ++k) system.process(seq.frame(k * stride));
    const auto trajectory = system.trajectory();  // too few poses for an ATE: the run failed
    ate[recovery] = trajectory.size() >= 3 ? eval::evaluate_ate(gt, trajectory).translation.rmse
                                           : std::numeric_limits<double>::infinity();
    lost[recovery] = system.lost_frames();
    if (recovery)
      for (const FrameRecord& f : system.frames()) checked += f.feature_checked, retried += f.feature_guess;
  }
  std::cout << "stride " << stride << ": without the feature check " << lost[0] << " lost, ATE " << ate[0]
            << " m; with it " << lost[1] << " lost, ATE " << ate[1] << " m (" << checked << " checked, "
            << retried << " tracked from the feature pose)\n";
  EXPECT_EQ(lost[1], 0u);
  EXPECT_LT(ate[1], 0.02);
  EXPECT_GT(checked, n / 2) << "the motion is large: most frames are checked";
  EXPECT_TRUE(lost[0] > 0 || ate[0] > 2 * ate[1]) << "the sequence must be hard without the check";
}

// The same fast camera with a wider coarse search instead of the features (an option, off by default):
// it tracks frames the plain tracker loses from the constant-velocity guess.
TEST(System, AFastCameraIsTrackedFurtherWithTheWideSearch) {
  const SyntheticSequence seq(/*noise=*/false);
  const std::size_t stride = 12, n = 40;
  std::size_t lost[2] = {0, 0}, searched = 0;
  for (const bool wide : {false, true}) {
    PipelineConfig c = small_config();
    c.use_backend = false;
    c.recovery.use_features = false;
    c.wide_search.enabled = wide;
    System system(c, seq.camera());
    for (std::size_t k = 0; k < n; ++k) system.process(seq.frame(k * stride));
    lost[wide] = system.lost_frames();
    if (wide)
      for (const FrameRecord& f : system.frames()) searched += f.wide_search;
  }
  std::cout << "stride " << stride << " without features: " << lost[0] << " lost; with the wide search "
            << lost[1] << " lost (" << searched << " frames tracked from it)\n";
  EXPECT_GT(searched, 0u);
  EXPECT_LT(lost[1], lost[0]);
}

// A fast camera in a textureless random room: ORB finds a few dozen keypoints at most, so a missing feature
// pose says nothing, and the dense result must be kept. With the unconfirmed rule applied regardless
// (informative_keypoints 0), every loss starts a one-frame sub-map that the next fast frame overlaps too
// little (0.1-0.4 of its pixels in this room), and the losses cascade.
TEST(System, AFastCameraWithoutTextureIsNotLostForWantOfFeatures) {
  const SyntheticSequence seq(/*noise=*/true, sim::Texturing::Textureless);
  const std::size_t stride = 8, n = 40;
  std::size_t lost[3] = {0, 0, 0}, checked = 0;
  for (const int mode : {0, 1, 2}) {  // 0: no check, 1: the rule regardless of keypoints, 2: defaults
    PipelineConfig c;  // the default 1 cm voxels: the noisy one-frame sub-maps the cascade needs
    c.use_backend = false;
    // The widened normal gate lets many frames match such a sub-map (session 16's first version: mode 1
    // lost 29 against 21, too few for this test): off, so that the cascade this rule prevents still shows.
    c.tracker.widen_normal_gate = false;
    c.recovery.enabled = mode != 0;
    if (mode == 1) c.recovery.informative_keypoints = 0;
    System system(c, seq.camera());
    for (std::size_t k = 0; k < n; ++k) system.process(seq.frame(k * stride));
    lost[mode] = system.lost_frames();
    if (mode == 2)
      for (const FrameRecord& f : system.frames()) checked += f.feature_checked;
  }
  std::cout << "textureless room, stride " << stride << ": lost " << lost[0] << " without the check, "
            << lost[1] << " with the rule regardless of keypoints, " << lost[2] << " with the defaults ("
            << checked << " checked)\n";
  EXPECT_GT(checked, n / 2) << "the motion is large: most frames are checked";
  EXPECT_LE(lost[2], lost[0]);
  EXPECT_GT(lost[1], lost[2] + n / 4) << "the rule regardless of keypoints no longer cascades: the test "
                                         "shows nothing";
}

// A kidnapped camera: frames 0-119 of the synthetic loop, then a jump to frames 480-599 (the loop's end,
// which comes back to where it started). The jump is a loss; the new sub-map is unanchored, its frames
// leave the trajectory, until a frame in it is relocalised against the first part's sub-maps. Then the
// whole second part is in the first part's frame. (Without the feature check, the tracker locks frame 480
// onto the wrong wall with 0.15 of its pixels and never reports the jump: ATE 0.59 m.)
TEST(System, AKidnappedCameraIsRelocalisedIntoTheMap) {
  const SyntheticSequence seq(/*noise=*/false);
  const std::vector<std::size_t> frames = kidnap_frames();
  const std::vector<io::StampedPose> gt = ground_truth_of(seq, frames);
  for (const bool relocalise : {false, true}) {
    PipelineConfig c = small_config();
    c.relocalisation.enabled = relocalise;
    c.place_recognition.enabled = relocalise;  // a learned loop would anchor the segment at the end

    System system(c, seq.camera());
    for (const std::size_t i : frames) system.process(seq.frame(i));
    system.finish();
    EXPECT_TRUE(system.backend_errors().empty());
    EXPECT_GE(system.lost_frames(), 1u) << "the jump loses the camera";
    if (!relocalise) {
      EXPECT_TRUE(system.relocalisations().empty());
      EXPECT_LT(system.tracked_fraction(), 0.6) << "the second part is never put back";
      EXPECT_EQ(system.trajectory().size(),
                std::size_t(system.tracked_fraction() * double(frames.size()) + 0.5));
      continue;
    }
    ASSERT_GE(system.relocalisations().size(), 1u);
    const RelocalisationEvent& r = system.relocalisations().front();
    std::cout << "relocalised frame " << r.frame << " of sub-map " << r.submap << " against sub-map "
              << r.target << " (" << r.feature_inliers << " ORB inliers, dense inlier fraction "
              << r.inlier_fraction << "), tracked fraction " << system.tracked_fraction() << "\n";
    EXPECT_GE(system.tracked_fraction(), 0.9);
    const auto ate = eval::evaluate_ate(gt, system.trajectory());
    EXPECT_LT(ate.translation.rmse, 0.02);
    // The relocalised frame's world pose against the ground truth (the first frame defines the world).
    for (const FrameRecord& f : system.frames())
      if (f.index == r.frame) {
        const Pose error = world_pose_error(seq, system, f);
        EXPECT_LT(error.translation().norm(), 0.05);
        EXPECT_LT(rotation_angle(error.linear()), 2.0 * M_PI / 180.0);
      }
  }
}

// The kidnap above with the ORB relocalisation of frames switched off (no keyframe can reach its inlier
// count): the segment's first closed sub-map is described on another thread while tracking goes on, matched
// against the anchored sub-maps' descriptors and verified, and the segment is anchored by it.
TEST(System, AClosedUnanchoredSubmapIsRelocalisedByItsDescriptors) {
  const SyntheticSequence seq(/*noise=*/false);
  const std::vector<std::size_t> frames = kidnap_frames();
  const std::vector<io::StampedPose> gt = ground_truth_of(seq, frames);
  PipelineConfig c = small_config();
  c.relocalisation.min_inliers = 100000;  // the ORB path never relocalises
  c.submaps.max_translation = 0.5;        // closed sub-maps every ~15 frames of the segment
  System system(c, seq.camera());
  for (const std::size_t i : frames) system.process(seq.frame(i));
  system.finish();
  EXPECT_TRUE(system.backend_errors().empty());
  for (const LoopCandidate& l : system.relocalisation_candidates())
    std::cout << "sub-map " << l.submap << " -> " << l.candidate << ": " << l.inliers
              << " RANSAC inliers, overlap " << l.inlier_fraction << " / " << l.reverse_inlier_fraction
              << (l.accepted ? ", accepted" : ", rejected: " + l.reason) << "\n";
  ASSERT_GE(system.relocalisations().size(), 1u);
  const RelocalisationEvent& r = system.relocalisations().front();
  EXPECT_EQ(r.by, RelocalisationEvent::By::Descriptors);
  const Submap& relocalised = system.submaps()[std::size_t(r.submap)];
  const Submap& target = system.submaps()[std::size_t(r.target)];
  const Pose truth =
      seq.poses[target.keyframe.frame_index].inverse() * seq.poses[relocalised.keyframe.frame_index];
  const Pose error = truth.inverse() * r.T_target_submap;
  EXPECT_LT(error.translation().norm(), 0.05);
  EXPECT_LT(rotation_angle(error.linear()), 2.0 * M_PI / 180.0);
  EXPECT_GE(system.tracked_fraction(), 0.9);
  EXPECT_LT(eval::evaluate_ate(gt, system.trajectory()).translation.rmse, 0.02);
}

// A camera lost in its first frames and never relocalised: frames 0, 2, 4 of the synthetic loop, then a
// jump to the far side (frames 300-398). The second part is the larger map and is kept: its first keyframe
// becomes the world frame, the first part's frames have no known pose, and its sub-map stays out of the
// global map.
TEST(System, TheLargestMapIsKeptWhenTheFirstPartIsNeverFoundAgain) {
  const SyntheticSequence seq(/*noise=*/false);
  std::vector<std::size_t> frames = {0, 2, 4};
  for (std::size_t i = 300; i < 400; i += 2) frames.push_back(i);
  PipelineConfig c = small_config();
  c.relocalisation.enabled = false;  // what is tested is the choice at the end, not whether it relocalises
  System system(c, seq.camera());
  for (const std::size_t i : frames) system.process(seq.frame(i));
  system.finish();
  EXPECT_TRUE(system.backend_errors().empty());
  ASSERT_GE(system.lost_frames(), 1u) << "the jump loses the camera";
  EXPECT_TRUE(system.largest_map_kept());
  EXPECT_FALSE(system.submaps()[0].anchored);
  const auto trajectory = system.trajectory();
  EXPECT_GE(trajectory.size(), 45u);
  EXPECT_NEAR(system.tracked_fraction(), double(trajectory.size()) / double(frames.size()), 1e-12);
  for (const auto& p : trajectory) EXPECT_GE(p.timestamp, 1.0 + 300.0 / 30.0 - 1e-9);
  EXPECT_TRUE(within(trajectory.front().T_world_camera, 1e-6, 1e-4))
      << "the kept map's first keyframe is the world";
  EXPECT_LT(eval::evaluate_ate(ground_truth_of(seq, frames), trajectory).translation.rmse, 0.02);

  map::TsdfVolume anchored_only(c.tsdf);
  for (const Submap& s : system.submaps())
    if (s.anchored) map::fuse_into(anchored_only, *s.volume->pin(), s.T_world_submap);
  EXPECT_EQ(system.fuse_global().num_blocks(), anchored_only.num_blocks());
  EXPECT_GT(anchored_only.num_blocks(), 0u);
}

// End to end with the sparse back-end on the synthetic loop start (320x240, sub-maps every 0.5 m): every
// closed sub-map becomes a keyframe, consecutive keyframes share features, bundle adjustment runs and its
// poses reach the sub-maps, and the trajectory stays as accurate as without the back-end.
TEST(System, BackEndOptimisesSubmapPosesWithoutLosingAccuracy) {
  const SyntheticSequence seq(/*noise=*/false);
  const std::size_t n = 150;
  double ate[2] = {0.0, 0.0};
  for (const bool use_backend : {false, true}) {
    PipelineConfig config = small_config();
    config.submaps.max_translation = 0.5;
    config.use_backend = use_backend;
    System system(config, seq.camera());
    for (std::size_t i = 0; i < n; ++i) system.process(seq.frame(i));
    system.finish();
    ate[use_backend] = eval::evaluate_ate(ground_truth(seq, n), system.trajectory()).translation.rmse;
    if (!use_backend) {
      EXPECT_TRUE(system.backend_reports().empty());
      continue;
    }
    const auto reports = system.backend_reports();
    EXPECT_TRUE(system.backend_errors().empty());
    ASSERT_EQ(reports.size(), system.submaps().size() + 1);  // + the global BA at finish()
    EXPECT_EQ(reports.back().keyframe, -1);
    int refined = 0, loops = 0;
    for (const auto& r : reports) {
      if (r.keyframe < 0) continue;
      EXPECT_GT(r.stats.keypoints, 100);
      refined += r.stats.refined;
      loops += r.loop_constraints;
      EXPECT_TRUE(r.keyframe == 0 || r.ba_usable) << "keyframe " << r.keyframe;
    }
    EXPECT_GE(refined, static_cast<int>(reports.size()) / 2) << "most keyframes match their predecessors";
    // Sub-map 2 starts ~1 m from sub-map 0 and sees much of it: a dense loop constraint, aligned on the
    // worker thread while the front-end integrates (the ThreadSanitizer run covers it).
    EXPECT_GE(loops, 1);
  }
  std::printf("ATE without / with back-end: %.4f / %.4f m\n", ate[0], ate[1]);
  EXPECT_LT(ate[1], 0.01);
  EXPECT_LT(ate[1], ate[0] + 0.002);  // not worse beyond 2 mm
}

// With the back-end waited for after each keyframe (and each descriptor relocalisation), a run does not
// depend on thread timing: two runs of the kidnap (a relocalisation, loops, bundle adjustment) agree. (On
// this small case the runs without the mode differ by only ~1e-13, when the worker's poses arrive; with it
// no difference was seen in 6 runs. BackendLink.ASynchronousLink... tests the mode's contract itself.)
TEST(System, ASynchronousBackEndMakesARunRepeatable) {
  const SyntheticSequence seq(/*noise=*/false);
  const std::vector<std::size_t> frames = kidnap_frames();
  PipelineConfig c = small_config();
  c.synchronous_backend = true;
  c.submaps.max_translation = 0.5;  // closed sub-maps in the second part: descriptor relocalisations too
  std::vector<std::vector<io::StampedPose>> trajectories;
  std::vector<std::size_t> relocalisations, loops;
  for (int run = 0; run < 2; ++run) {
    System system(c, seq.camera());
    for (const std::size_t i : frames) system.process(seq.frame(i));
    system.finish();
    EXPECT_TRUE(system.backend_errors().empty());
    trajectories.push_back(system.trajectory());
    relocalisations.push_back(system.relocalisations().size());
    loops.push_back(system.loop_candidates().size());
  }
  EXPECT_GE(relocalisations[0], 1u) << "the kidnap is relocalised";
  EXPECT_EQ(relocalisations[0], relocalisations[1]);
  EXPECT_EQ(loops[0], loops[1]);
  ASSERT_EQ(trajectories[0].size(), trajectories[1].size());
  double largest = 0.0;
  for (std::size_t i = 0; i < trajectories[0].size(); ++i)
    largest = std::max(
        largest, (trajectories[0][i].T_world_camera.matrix() - trajectories[1][i].T_world_camera.matrix())
                     .cwiseAbs()
                     .maxCoeff());
  EXPECT_LT(largest, 1e-9) << "the two runs' poses";
}

// A run stopped early (Finish::Prompt) does not hand the open sub-map to the back-end nor run the final
// global bundle adjustment; the keyframes submitted before are done and their poses applied.
TEST(System, APromptFinishSkipsTheLastKeyframeAndTheGlobalBundleAdjustment) {
  const SyntheticSequence seq(/*noise=*/false);
  PipelineConfig config = small_config();
  config.submaps.max_translation = 0.5;
  System system(config, seq.camera());
  for (std::size_t i = 0; i < 90; ++i) system.process(seq.frame(i));
  ASSERT_GE(system.submaps().size(), 2u);
  system.finish(System::Finish::Prompt);
  const auto reports = system.backend_reports();
  EXPECT_TRUE(system.backend_errors().empty());
  ASSERT_EQ(reports.size(), system.submaps().size() - 1);  // the closed sub-maps only
  for (const auto& r : reports) EXPECT_GE(r.keyframe, 0) << "no global BA";
  EXPECT_EQ(system.trajectory().size(), 90u);
}

// A frame's world pose, composed from its sub-map's pose and its pose in the sub-map, is where the camera
// truly was (relative to the first frame), across several sub-maps (small keyframe thresholds).
TEST(System, FramesFollowTheirSubmapPose) {
  const SyntheticSequence seq(false);
  PipelineConfig config = small_config();
  config.submaps.max_translation = 0.05;
  config.use_backend = false;  // poses from odometry alone: nothing moves the sub-maps afterwards
  System system(config, seq.camera());
  for (std::size_t i = 0; i < 20; ++i) system.process(seq.frame(i));
  ASSERT_GE(system.submaps().size(), 3u);  // sub-maps 5 cm apart: a wrong composition is off by as much
  for (const auto& record : system.frames()) {
    ASSERT_FALSE(record.lost) << record.index;
    const Pose truth = seq.poses[0].inverse() * seq.poses[record.index];
    const Pose error = truth.inverse() * system.T_world_camera(record);
    EXPECT_LT(error.translation().norm(), 0.01) << "frame " << record.index;
    EXPECT_LT(rotation_angle(error.linear()), 0.5 * 3.14159265 / 180.0) << "frame " << record.index;
  }
}

// Frames without depth before any frame with it start no map: they are lost (no depth, no sub-map, no
// pose), and the first frame with depth is the world frame.
TEST(System, TheMapStartsAtTheFirstFrameWithDepth) {
  const SyntheticSequence seq(false);
  System system(small_config(), seq.camera());
  for (std::size_t i = 0; i < 2; ++i) {
    RgbdFrame blank = seq.frame(i);
    blank.depth.setTo(0.0f);
    const auto& r = system.process(blank);
    EXPECT_TRUE(r.lost);
    EXPECT_EQ(r.lost_reason, odometry::LostReason::NoDepth);
    EXPECT_EQ(r.submap, -1);
    EXPECT_FALSE(system.pose_known(r));
  }
  EXPECT_TRUE(system.submaps().empty());
  for (std::size_t i = 2; i < 6; ++i) EXPECT_FALSE(system.process(seq.frame(i)).lost) << i;
  ASSERT_EQ(system.submaps().size(), 1u);
  EXPECT_EQ(system.submaps()[0].first_frame, seq.frame(2).index);
  EXPECT_EQ(system.trajectory().size(), 4u);
  system.finish();
  EXPECT_DOUBLE_EQ(system.tracked_fraction(), 4.0 / 6.0);
}

TEST(System, BlankFramesAreLostButDoNotSpawnSubmaps) {
  const SyntheticSequence seq(false);
  System system(small_config(), seq.camera());
  for (std::size_t i = 0; i < 3; ++i) system.process(seq.frame(i));
  RgbdFrame blank = seq.frame(3);
  blank.depth.setTo(0.0f);
  const auto& r = system.process(blank);
  EXPECT_TRUE(r.lost);
  EXPECT_EQ(r.lost_reason, odometry::LostReason::NoDepth);
  EXPECT_EQ(system.submaps().size(), 1u);
  const auto& next = system.process(seq.frame(4));  // tracking resumes against the kept model
  EXPECT_FALSE(next.lost);
}

TEST(System, GlobalFusionMeshesTheScene) {
  const SyntheticSequence seq(false);
  System system(small_config(), seq.camera());
  for (std::size_t i = 0; i < 20; ++i) system.process(seq.frame(i));
  const auto mesh = system.fuse_global().extract_mesh();
  EXPECT_GT(mesh.triangles.size(), 1000u);
  // The vertices (in the first camera's frame = world) lie on the true surface: median well under a voxel,
  // and all but a few (spurious crossings at silhouettes, where the truncation band ends) within 1.5 voxels.
  const Pose T_gt_world = seq.poses[0];
  std::vector<double> d;
  for (const auto& v : mesh.vertices) d.push_back(seq.scene.distance(T_gt_world * v.cast<double>()));
  std::sort(d.begin(), d.end());
  EXPECT_LT(d[d.size() / 2], 0.005);
  EXPECT_LT(d[d.size() * 98 / 100], 0.03);
}

// The end-of-run fusion that frees the sub-maps gives the very same global map as fuse_global (voxel for
// voxel; the block order depends on the threads).
TEST(System, ReleaseIntoGlobalFusesAsFuseGlobalAndFreesTheSubmaps) {
  const SyntheticSequence seq(false);
  PipelineConfig config = small_config();
  config.submaps.max_translation = 0.1;  // ~1.6 cm per frame: several sub-maps in 20 frames
  System system(config, seq.camera());
  for (std::size_t i = 0; i < 20; ++i) system.process(seq.frame(i));
  system.finish();
  ASSERT_GE(system.submaps().size(), 2u);
  const map::TsdfVolume expected = system.fuse_global();
  const std::size_t poses = system.trajectory().size();
  const map::TsdfVolume global = system.release_into_global();
  std::size_t keyframe_bytes = 0;  // the keyframes stay
  for (const auto& s : system.submaps()) {
    EXPECT_EQ(s.volume, nullptr);
    keyframe_bytes += s.keyframe.images->memory_bytes();
  }
  EXPECT_EQ(system.map_memory_bytes(), keyframe_bytes);
  EXPECT_EQ(system.trajectory().size(), poses);
  ASSERT_EQ(global.num_blocks(), expected.num_blocks());
  ASSERT_GT(global.num_blocks(), 100u);
  for (std::size_t i = 0; i < global.num_blocks(); ++i) {
    const auto index = static_cast<std::int32_t>(i);
    const std::int32_t other = expected.find_block(global.pool().coord(index));
    ASSERT_GE(other, 0) << "block " << global.pool().coord(index).transpose();
    EXPECT_EQ(
        std::memcmp(&global.pool().block(index), &expected.pool().block(other), sizeof(map::VoxelBlock)), 0)
        << "block " << global.pool().coord(index).transpose();
  }
}

TEST(System, WrongImageSizeIsAnInputError) {
  const SyntheticSequence seq(false);
  System system(small_config(), seq.camera());
  RgbdFrame f = seq.frame(0);
  cv::resize(f.depth, f.depth, cv::Size(160, 120));
  EXPECT_THROW(system.process(f), InputError);
}

/// Constructing a System with `c` throws an InputError whose message names `field`.
void expect_error_naming(const PipelineConfig& c, const std::string& field) {
  try {
    System system(c, PinholeCamera{});
    ADD_FAILURE() << "a bad " << field << " was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(System, BadConfigIsAnInputError) {
  PipelineConfig c;
  c.model_downscale = 3;
  EXPECT_THROW(System(c, PinholeCamera{}), InputError);
  c = PipelineConfig{};
  c.submaps.max_translation = -1.0;
  EXPECT_THROW(System(c, PinholeCamera{}), InputError);
  c = PipelineConfig{};
  c.verification.min_inlier_fraction = 1.5;  // a fraction above 1
  expect_error_naming(c, "pipeline.verification: min_inlier_fraction");
  c = PipelineConfig{};
  c.loops.sigma_rotation = 0.0;
  EXPECT_THROW(System(c, PinholeCamera{}), InputError);
  c = PipelineConfig{};
  c.model_refresh.max_frames = 0;
  EXPECT_THROW(System(c, PinholeCamera{}), InputError);
  c = PipelineConfig{};
  c.model_refresh.max_translation = -0.1;
  EXPECT_THROW(System(c, PinholeCamera{}), InputError);
  c = PipelineConfig{};
  c.submaps.handover_min_coverage = 1.5;  // a coverage above 1
  expect_error_naming(c, "pipeline.submaps: handover_min_coverage");
  c = PipelineConfig{};
  c.submaps.handover_frames = -1;
  EXPECT_THROW(System(c, PinholeCamera{}), InputError);
}

}  // namespace
}  // namespace fdslam::pipeline
