// The keyframe worker: order checks, errors from a job come back as messages, finish() waits, and the
// destructor does not hang with jobs queued.
#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "fdslam/backend/sparse_backend.hpp"
#include "fdslam/core/error.hpp"
#include "test_data.hpp"

namespace fdslam::backend {
namespace {

KeyframeJob blank_job(int keyframe) {
  KeyframeJob job;
  job.keyframe = keyframe;
  job.colour = cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(128));
  job.points = [] { return cv::Mat(480, 640, CV_32FC3, cv::Scalar::all(std::nan(""))); };
  return job;
}

TEST(SparseBackend, PublishesOnePosePerKeyframe) {
  SparseBackend backend{PinholeCamera{}};
  Pose step = Pose::Identity();
  step.translation() = Vec3(0.5, 0.0, 0.0);
  for (int k = 0; k < 3; ++k) {
    KeyframeJob job = blank_job(k);
    job.T_previous_keyframe = k == 0 ? Pose::Identity() : step;
    backend.submit(std::move(job));
  }
  backend.finish();
  std::vector<Pose> poses;
  std::uint64_t version = 0;
  ASSERT_TRUE(backend.latest_poses(poses, version));
  ASSERT_EQ(poses.size(), 3u);
  // A featureless image: no matches, the odometry alone places the keyframes.
  EXPECT_NEAR(poses[2].translation().x(), 1.0, 1e-9);
  EXPECT_FALSE(backend.latest_poses(poses, version));  // nothing newer
  EXPECT_EQ(backend.reports().size(), 3u);
  EXPECT_TRUE(backend.errors().empty());
}

TEST(SparseBackend, AGlobalBundleAdjustmentRunsAfterTheKeyframesBeforeIt) {
  SparseBackend backend{PinholeCamera{}};
  backend.submit(blank_job(0));
  backend.submit(blank_job(1));
  backend.request_global_ba();
  backend.finish();  // waits for the global BA too
  const auto reports = backend.reports();
  ASSERT_EQ(reports.size(), 3u);
  EXPECT_EQ(reports[0].keyframe, 0);
  EXPECT_EQ(reports[1].keyframe, 1);
  EXPECT_EQ(reports[2].keyframe, -1);
  EXPECT_EQ(reports[2].ba_keyframes, 2);
  EXPECT_TRUE(reports[2].ba_usable);
}

// Featureless keyframes 0.5 m apart by odometry; keyframe 2's loop constraint says 0.9 m from keyframe 0
// instead of 1.0 m, with the odometry's sigmas. The chain (two constraints, variance 2 sigma^2) and the loop
// (sigma^2) average to x_2 = (1.0 / 2 + 0.9) / (1 / 2 + 1) = 0.9333 m.
TEST(SparseBackend, LoopConstraintsJoinBundleAdjustment) {
  SparseBackend backend{PinholeCamera{}};
  Pose step = Pose::Identity();
  step.translation() = Vec3(0.5, 0.0, 0.0);
  std::size_t poses_seen = 0;
  for (int k = 0; k < 3; ++k) {
    KeyframeJob job = blank_job(k);
    job.T_previous_keyframe = k == 0 ? Pose::Identity() : step;
    if (k == 2)
      job.loop_constraints = [&](const std::vector<Pose>& poses) {
        poses_seen = poses.size();
        Pose T_0_2 = Pose::Identity();
        T_0_2.translation() = Vec3(0.9, 0.0, 0.0);
        const SparseBackendConfig c;
        return std::vector<RelativePoseConstraint>{
            {0, 2, T_0_2, c.odometry_sigma_translation, c.odometry_sigma_rotation}};
      };
    backend.submit(std::move(job));
  }
  backend.finish();
  EXPECT_EQ(poses_seen, 3u) << "the callable sees keyframes 0..2";
  std::vector<Pose> poses;
  std::uint64_t version = 0;
  ASSERT_TRUE(backend.latest_poses(poses, version));
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_NEAR(poses[2].translation().x(), 0.9 + 0.1 / 3.0, 1e-4);
  EXPECT_NEAR(poses[1].translation().x(), 0.5 - 0.1 / 3.0, 1e-4);
  const auto reports = backend.reports();
  ASSERT_EQ(reports.size(), 3u);
  EXPECT_EQ(reports[2].loop_constraints, 1);
  EXPECT_EQ(reports[2].ba_keyframes, 3);
  EXPECT_TRUE(backend.errors().empty());
}

TEST(SparseBackend, ALoopConstraintThatIsNotALoopIsAnError) {
  SparseBackend backend{PinholeCamera{}};
  for (int k = 0; k < 3; ++k) {
    KeyframeJob job = blank_job(k);
    if (k == 2)  // from the previous keyframe: that is the odometry's
      job.loop_constraints = [](const std::vector<Pose>&) {
        return std::vector<RelativePoseConstraint>{{1, 2, Pose::Identity(), 0.01, 0.01}};
      };
    backend.submit(std::move(job));
  }
  backend.finish();
  const auto errors = backend.errors();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("loop constraint 1 -> 2"), std::string::npos) << errors[0];
}

TEST(SparseBackend, ALostKeyframeMayBeRelocalisedAgainstThePreviousOne) {
  SparseBackend backend{PinholeCamera{}};
  backend.submit(blank_job(0));
  KeyframeJob lost = blank_job(1);
  lost.odometry_lost = true;  // T_previous_keyframe (identity) is a guess, sigmas 1 m / 1 rad
  lost.loop_constraints = [](const std::vector<Pose>&) {
    Pose T_0_1 = Pose::Identity();
    T_0_1.translation() = Vec3(0.4, 0.0, 0.0);
    return std::vector<RelativePoseConstraint>{{0, 1, T_0_1, 0.005, 0.002}};
  };
  backend.submit(std::move(lost));
  backend.finish();
  EXPECT_TRUE(backend.errors().empty());
  std::vector<Pose> poses;
  std::uint64_t version = 0;
  ASSERT_TRUE(backend.latest_poses(poses, version));
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_NEAR(poses[1].translation().x(), 0.4, 1e-3) << "the alignment outweighs the guess";
}

TEST(SparseBackend, KeyframesMustComeInOrder) {
  SparseBackend backend{PinholeCamera{}};
  EXPECT_THROW(backend.submit(blank_job(1)), InputError);
  backend.submit(blank_job(0));
  EXPECT_THROW(backend.submit(blank_job(0)), InputError);
}

TEST(SparseBackend, RejectsBadConfig) {
  for (const double scale : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    SparseBackendConfig c;
    c.feature_sigma_scale = scale;
    try {
      c.validate();
      ADD_FAILURE() << "feature_sigma_scale " << scale << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("feature_sigma_scale"), std::string::npos) << e.what();
    }
  }
  SparseBackendConfig c;
  c.odometry_sigma_rotation = 0.0;
  EXPECT_THROW(c.validate(), InputError);
  EXPECT_NO_THROW(SparseBackendConfig{}.validate());
}

TEST(SparseBackend, AFailingJobIsReportedAndTheNextOneRuns) {
  SparseBackend backend{PinholeCamera{}};
  KeyframeJob bad = blank_job(0);
  bad.points = []() -> cv::Mat { throw std::runtime_error("ray-cast failed"); };
  backend.submit(std::move(bad));
  KeyframeJob wrong_size = blank_job(1);
  wrong_size.points = [] { return cv::Mat(10, 10, CV_32FC3); };
  backend.submit(std::move(wrong_size));
  backend.finish();
  const auto errors = backend.errors();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("ray-cast failed"), std::string::npos);
  EXPECT_NE(errors[1].find("keyframe 1"), std::string::npos);
}

TEST(SparseBackend, DestructionWithQueuedJobsDoesNotHang) {
  auto backend = std::make_unique<SparseBackend>(PinholeCamera{});
  for (int k = 0; k < 20; ++k) {
    KeyframeJob job = blank_job(k);
    job.points = [] {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      return cv::Mat(480, 640, CV_32FC3, cv::Scalar::all(std::nan("")));
    };
    backend->submit(std::move(job));
  }
  // Destruction returns after the running job, dropping the queued ones: well under the 20 x 100 ms that
  // running them all would take (a hang fails by ctest's timeout).
  const auto start = std::chrono::steady_clock::now();
  backend.reset();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 1.0);
}

}  // namespace
}  // namespace fdslam::backend
