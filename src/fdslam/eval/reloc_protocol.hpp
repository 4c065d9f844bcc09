#pragma once
// The frame-pair relocalisation benchmark's protocol (FD-SLAM, Table III): frames selected on motion, pairs
// of selected frames that share view, drawn with a fixed seed; a pair succeeds when its estimated relative
// pose is within 0.2 rad and 0.2 m of the truth.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/eval/covisibility.hpp"

namespace fdslam::eval {

struct RelocProtocol {
  double min_rotation = 0.2;         ///< rad; a frame is selected when it differs from the last selected
  double min_translation = 0.2;      ///< m    one by this rotation or this translation
  double success_rotation = 0.2;     ///< rad; a pair succeeds below both errors
  double success_translation = 0.2;  ///< m
  std::size_t max_pairs = 500;       ///< pairs drawn (all covisible ones when fewer)
  std::uint64_t seed = 1;            ///< the draw
  CovisibilityConfig covisibility;

  /// Throws InputError naming `what` and the field for values that cannot work.
  void validate(const std::string& what) const;
};

/// Frame indices, from the first frame with a pose on: each next one differs from the previously selected
/// frame by >= min_rotation or >= min_translation. `poses[i]` is frame i's T_world_camera.
std::vector<std::size_t> select_frames(const std::vector<Pose>& poses, const RelocProtocol& protocol);

/// Two selected frames that share view: `a` is the reference of the co-visibility test, a < b.
struct FramePair {
  std::size_t a = 0;
  std::size_t b = 0;
  double overlap = 0.0;  ///< the co-visible fraction of a's points
};

/// All pairs of `selected` frames that share view (the reference is the earlier frame), shuffled with the
/// seed and cut to max_pairs, then sorted. `depth_of(i)` returns frame i's depth (CV_32FC1 metres).
std::vector<FramePair> draw_covisible_pairs(const std::vector<std::size_t>& selected,
                                            const std::vector<Pose>& poses,
                                            const std::function<cv::Mat(std::size_t)>& depth_of,
                                            const PinholeCamera& camera, const RelocProtocol& protocol);

/// One method's result on one pair.
struct PairOutcome {
  bool estimated = false;        ///< the method returned a pose (otherwise the identity is scored)
  double translation_error = 0;  ///< m, |t_est - t_true| of T_a_b
  double rotation_error = 0;     ///< rad, angle of R_est^T R_true
  double ms = 0;                 ///< time for the pair: both views described, matched, RANSAC
  std::size_t correspondences = 0;
  std::size_t inliers = 0;
};

/// Scores an estimate of T_a_b (the identity when `estimate` is false) against the truth.
PairOutcome score_pair(const Pose& T_a_b_estimate, const Pose& T_a_b_true, bool estimated);

struct MethodSummary {
  std::size_t pairs = 0;
  std::size_t estimated = 0;  ///< pairs with a pose from the method
  double success_rate = 0;    ///< fraction of all pairs
  double trans_rmse = 0;      ///< m, over all pairs
  double rot_rmse_deg = 0;    ///< degrees, over all pairs
  double ms_per_pair = 0;     ///< median
  double median_inliers = 0;
};

MethodSummary summarise(const std::vector<PairOutcome>& outcomes, const RelocProtocol& protocol);

}  // namespace fdslam::eval
