// Frame-to-frame tracking on the real sequences: frame i against the surface of frame i-1 (a proxy for the
// ray-cast model), model and frame at 320x240 as the pipeline will run. The short tests check accuracy
// loosely; the DISABLED_ benchmarks print timings and relative-pose errors vs ground truth (run with
// --gtest_also_run_disabled_tests --gtest_filter='*Benchmark*').
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "fdslam/core/timer.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/odometry/motion.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/odometry/tracker.hpp"
#include "odometry_test_util.hpp"
#include "test_data.hpp"

namespace fdslam::odometry {
namespace {

struct RunStats {
  std::vector<double> pyramid_ms, track_ms, total_ms;
  std::vector<double> translation_mm, rotation_deg;  ///< relative-pose errors of tracked (Ok) pairs
  std::map<std::string, int> lost;                   ///< by reason
  int frames = 0;
};

/// The q-quantile; NaN for no values, so that a bound on it fails when nothing was measured.
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

/// Tracks frames 1..n-1 of the data set, each against the previous frame's level 0 (the model, 320x240),
/// with a constant-velocity guess from the estimated (chained) poses. Times: frame pyramid (640x480 in,
/// 3 levels from 320x240) and track() (incl. the model pyramid), each the fastest of `repeats` runs.
RunStats run_frame_to_frame(const io::Dataset& data, std::size_t n, int repeats = 1,
                            const TrackerConfig& config = {}) {
  const Tracker tracker(config);
  const cv::Size base(data.camera().width / 2, data.camera().height / 2);
  RunStats s;
  RgbdFrame prev = data.frame(0);
  FramePyramid prev_pyramid = build_pyramid(prev.depth, prev.colour, data.camera(), config.levels, base);
  Pose W_prev2 = Pose::Identity(), W_prev1 = Pose::Identity();  // chained estimates, T_world_camera
  for (std::size_t i = 1; i < std::min(n, data.size()); ++i) {
    RgbdFrame f = data.frame(i);
    const Pose guess = W_prev1.inverse() * predict_constant_velocity(W_prev2, W_prev1);
    FramePyramid pyramid;
    TrackingResult r;
    double t_pyramid = 1e9, t_track = 1e9;
    for (int rep = 0; rep < repeats; ++rep) {  // the fastest of `repeats` runs: robust to a busy machine
      const Stopwatch clock;
      pyramid = build_pyramid(f.depth, f.colour, data.camera(), config.levels, base);
      const double t1 = clock.elapsed_ms();
      r = tracker.track(prev_pyramid.levels.front(), pyramid, guess);
      t_pyramid = std::min(t_pyramid, t1);
      t_track = std::min(t_track, clock.elapsed_ms() - t1);
    }
    s.pyramid_ms.push_back(t_pyramid);
    s.track_ms.push_back(t_track);
    s.total_ms.push_back(t_pyramid + t_track);
    ++s.frames;
    const Pose step = r.ok() ? r.T_model_camera : Pose::Identity();
    if (!r.ok()) ++s.lost[to_string(r.reason)];
    if (r.ok() && prev.T_world_camera && f.T_world_camera) {
      const auto e =
          testing::pose_error(prev.T_world_camera->inverse() * *f.T_world_camera, r.T_model_camera);
      s.translation_mm.push_back(1e3 * e.translation);
      s.rotation_deg.push_back(e.rotation_deg);
    }
    W_prev2 = r.ok() ? W_prev1 : W_prev1 * step;  // after a loss, restart with zero velocity
    W_prev1 = W_prev1 * step;
    prev = std::move(f);
    prev_pyramid = std::move(pyramid);
  }
  return s;
}

void print(const char* name, const RunStats& s) {
  std::printf("%s: %d frames, %zu tracked with ground truth, lost:", name, s.frames, s.translation_mm.size());
  for (const auto& [reason, count] : s.lost) std::printf(" %s=%d", reason.c_str(), count);
  std::printf(
      "\n  time ms (median / p90 / max): pyramid %.2f / %.2f, track %.2f / %.2f, total %.2f / %.2f / %.2f\n",
      percentile(s.pyramid_ms, 0.5), percentile(s.pyramid_ms, 0.9), percentile(s.track_ms, 0.5),
      percentile(s.track_ms, 0.9), percentile(s.total_ms, 0.5), percentile(s.total_ms, 0.9),
      percentile(s.total_ms, 1.0));
  std::printf(
      "  relative-pose error: translation median %.2f mm, RMSE %.2f mm, max %.2f mm; rotation median %.3f"
      " deg, RMSE %.3f deg, max %.3f deg\n",
      percentile(s.translation_mm, 0.5), rms(s.translation_mm), percentile(s.translation_mm, 1.0),
      percentile(s.rotation_deg, 0.5), rms(s.rotation_deg), percentile(s.rotation_deg, 1.0));
}

std::unique_ptr<io::Dataset> open_fr1_rpy(const std::string& folder) {
  io::DatasetConfig config;
  PinholeCamera c;
  c.fx = 517.3, c.fy = 516.5, c.cx = 318.6, c.cy = 255.3;
  config.intrinsics = c;
  return io::open_dataset(folder, config);
}

TEST(RealData, RedKitchenFrameToFrameIsAccurate) {
  FDSLAM_REQUIRE_DATA(folder, "7scenes_redkitchen");
  const RunStats s = run_frame_to_frame(*io::open_dataset(folder.string()), 20);
  EXPECT_TRUE(s.lost.empty());
  EXPECT_EQ(s.translation_mm.size(), 19u);
  EXPECT_LT(percentile(s.translation_mm, 0.5), 10.0);
  EXPECT_LT(percentile(s.rotation_deg, 0.5), 0.5);
}

TEST(RealData, Fr1RpyFrameToFrameIsAccurate) {
  FDSLAM_REQUIRE_DATA(folder, "tum_fr1_rpy");
  const RunStats s = run_frame_to_frame(*open_fr1_rpy(folder.string()), 20);
  EXPECT_GE(s.translation_mm.size(), 17u) << "at most 2 of the 19 pairs lost";
  EXPECT_LT(percentile(s.translation_mm, 0.5), 15.0);
  EXPECT_LT(percentile(s.rotation_deg, 0.5), 1.0);
}

TEST(Benchmark, DISABLED_RedKitchen200) {
  FDSLAM_REQUIRE_DATA(folder, "7scenes_redkitchen");
  const auto data = io::open_dataset(folder.string());
  print("RedKitchen, 2 threads (fastest of 3 runs per frame)", run_frame_to_frame(*data, 201, 3));
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  print("RedKitchen, 1 thread (fastest of 3)", run_frame_to_frame(*data, 201, 3));
}

TEST(Benchmark, DISABLED_Fr1Rpy150) {
  FDSLAM_REQUIRE_DATA(folder, "tum_fr1_rpy");
  const auto data = open_fr1_rpy(folder.string());
  print("fr1/rpy, 2 threads (fastest of 3 runs per frame)", run_frame_to_frame(*data, 150, 3));
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  print("fr1/rpy, 1 thread (fastest of 3)", run_frame_to_frame(*data, 150, 3));
}

}  // namespace
}  // namespace fdslam::odometry
