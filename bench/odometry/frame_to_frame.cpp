#include "frame_to_frame.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <spdlog/fmt/fmt.h>

#include "fdslam/core/se3.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/odometry/motion.hpp"
#include "fdslam/odometry/pyramid.hpp"

namespace fdslam::bench {

FrameToFrameStats run_frame_to_frame(const io::Dataset& data, std::size_t n, int repeats,
                                     const odometry::TrackerConfig& config) {
  using namespace odometry;
  const Tracker tracker(config);
  const cv::Size base(data.camera().width / 2, data.camera().height / 2);
  FrameToFrameStats s;
  RgbdFrame prev = data.frame(0);
  FramePyramid prev_pyramid = build_pyramid(prev.depth, prev.colour, data.camera(), config.levels, base);
  Pose W_prev2 = Pose::Identity(), W_prev1 = Pose::Identity();  // chained estimates, T_world_camera
  for (std::size_t i = 1; i < std::min(n, data.size()); ++i) {
    RgbdFrame f = data.frame(i);
    const Pose guess = W_prev1.inverse() * predict_constant_velocity(W_prev2, W_prev1);
    FramePyramid pyramid;
    TrackingResult r;
    double t_pyramid = 1e9, t_prepare = 1e9, t_track = 1e9;
    for (int rep = 0; rep < repeats; ++rep) {
      const Stopwatch clock;
      pyramid = build_pyramid(f.depth, f.colour, data.camera(), config.levels, base);
      const double t1 = clock.elapsed_ms();
      const PreparedModel model = tracker.prepare(prev_pyramid.levels.front());
      const double t2 = clock.elapsed_ms();
      r = tracker.track(model, pyramid, guess);
      t_pyramid = std::min(t_pyramid, t1);
      t_prepare = std::min(t_prepare, t2 - t1);
      t_track = std::min(t_track, clock.elapsed_ms() - t2);
    }
    s.pyramid_ms.push_back(t_pyramid);
    s.prepare_ms.push_back(t_prepare);
    s.track_ms.push_back(t_track);
    s.total_ms.push_back(t_pyramid + t_prepare + t_track);
    ++s.frames;
    const Pose step = r.ok() ? r.T_model_camera : Pose::Identity();
    if (!r.ok()) ++s.lost[to_string(r.reason)];
    if (r.ok() && prev.T_world_camera && f.T_world_camera) {
      const PoseError e = pose_error(prev.T_world_camera->inverse() * *f.T_world_camera, r.T_model_camera);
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

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

double rms(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) sum += x * x;
  return v.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(v.size()));
}

std::string format_frame_to_frame(const std::string& name, const FrameToFrameStats& s) {
  std::string out = fmt::format("{}: {} frames, {} tracked with ground truth, lost:", name, s.frames,
                                s.translation_mm.size());
  for (const auto& [reason, count] : s.lost) out += fmt::format(" {}={}", reason, count);
  out += fmt::format(
      "\n  time ms (median / p90 / max): pyramid {:.2f} / {:.2f}, model pyramid {:.2f} / {:.2f}, track "
      "{:.2f} / "
      "{:.2f}, total {:.2f} / {:.2f} / {:.2f}\n",
      percentile(s.pyramid_ms, 0.5), percentile(s.pyramid_ms, 0.9), percentile(s.prepare_ms, 0.5),
      percentile(s.prepare_ms, 0.9), percentile(s.track_ms, 0.5), percentile(s.track_ms, 0.9),
      percentile(s.total_ms, 0.5), percentile(s.total_ms, 0.9), percentile(s.total_ms, 1.0));
  out += fmt::format(
      "  relative-pose error: translation median {:.2f} mm, RMSE {:.2f} mm, max {:.2f} mm; rotation median "
      "{:.3f} deg, RMSE {:.3f} deg, max {:.3f} deg\n",
      percentile(s.translation_mm, 0.5), rms(s.translation_mm), percentile(s.translation_mm, 1.0),
      percentile(s.rotation_deg, 0.5), rms(s.rotation_deg), percentile(s.rotation_deg, 1.0));
  return out;
}

}  // namespace fdslam::bench
