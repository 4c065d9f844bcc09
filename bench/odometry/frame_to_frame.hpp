// Frame-to-frame tracking on a real sequence: frame i against the surface of frame i-1 (a proxy for the
// ray-cast model), model and frame at half resolution as the pipeline runs them. Shared by the accuracy
// tests (tests/odometry/test_real_data.cpp) and the timing benchmark (bench_frame_to_frame).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "fdslam/io/dataset.hpp"
#include "fdslam/odometry/tracker.hpp"

namespace fdslam::bench {

/// What run_frame_to_frame measured, per tracked pair.
struct FrameToFrameStats {
  /// Per frame, the fastest of the repeats: the frame pyramid, the model's (Tracker::prepare), track().
  std::vector<double> pyramid_ms, prepare_ms, track_ms, total_ms;
  std::vector<double> translation_mm,
      rotation_deg;                 ///< relative-pose errors of tracked pairs with ground truth
  std::map<std::string, int> lost;  ///< frames the tracker lost, by reason
  int frames = 0;                   ///< frames tracked (1 .. n-1)
};

/// Tracks frames 1..n-1 of `data`, each against the previous frame's level 0, with a constant-velocity guess
/// from the chained estimates. Times the frame pyramid (full resolution in, `config.levels` levels from half
/// resolution), the model's pyramid and gradients (Tracker::prepare) and track(), each the fastest of
/// `repeats` runs (robust to a busy machine).
FrameToFrameStats run_frame_to_frame(const io::Dataset& data, std::size_t n, int repeats = 1,
                                     const odometry::TrackerConfig& config = {});

/// The q-quantile (nearest rank); NaN for no values, so that a bound on it fails when nothing was measured.
double percentile(std::vector<double> v, double q);

/// The root mean square; 0 for no values.
double rms(const std::vector<double>& v);

/// The figures of `s` under the heading `name` (medians, p90 and max of the times; the pose errors).
std::string format_frame_to_frame(const std::string& name, const FrameToFrameStats& s);

}  // namespace fdslam::bench
