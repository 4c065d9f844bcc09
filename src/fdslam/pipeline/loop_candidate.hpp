#pragma once
// A loop or relocalisation candidate as the run reports it (stats.json `loops.candidates`,
// `relocalisation_candidates`), and the log that gathers them across threads.
#include <cstddef>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "fdslam/core/types.hpp"
#include "fdslam/pipeline/verification.hpp"

namespace fdslam::pipeline {

/// One candidate of one closed sub-map, as stats.json `loops` reports it.
struct LoopCandidate {
  int submap = 0;           ///< the closed sub-map (the query)
  int candidate = 0;        ///< the older sub-map
  int rank = 0;  ///< 0: nearest in global-descriptor space; -1: found near the pose guess; -2: injected
  float distance = 0.0f;    ///< between the global descriptors
  std::size_t matches = 0;  ///< mutual local-descriptor matches
  std::size_t inliers = 0;  ///< RANSAC inliers among them
  bool tracked = false;     ///< dense verification converged and passed the tracker's checks
  double inlier_fraction = 0.0;
  /// The candidate's keyframe against the closed sub-map (tried when inlier_fraction is too small; -1: not
  /// tried, or it did not track or disagreed).
  double reverse_inlier_fraction = -1.0;
  AlignmentScores scores;  ///< the second look (verification.hpp), when the dense check tracked
  double verify_ms = 0.0;  ///< time of the dense verification (both ways when the reverse was tried)
  bool accepted = false;
  std::string reason;  ///< why not accepted ("few inliers", "not tracked", "small overlap", "linked")
  Pose T_candidate_submap = Pose::Identity();

  /// What one dense check (verify_alignment) measured: tracked, inlier fraction, scores, time, its verdict
  /// and the corrected pose (reason is the caller's).
  void take(const AlignmentCheck& check) {
    tracked = check.tracked;
    inlier_fraction = check.inlier_fraction;
    scores = check.scores;
    verify_ms = check.ms;
    accepted = check.accepted;
    T_candidate_submap = check.T_target_view;
  }
  /// An accepted candidate refused after all, for `why` (nothing happens when `why` is empty).
  void refuse(std::string why) {
    if (!accepted || why.empty()) return;
    accepted = false;
    reason = std::move(why);
  }
};

/// Every loop candidate of a run, learned or dense (rank -1: found near the pose guess by
/// align_to_older_submaps). Thread-safe.
class LoopLog {
 public:
  void add(const std::vector<LoopCandidate>& candidates);
  std::vector<LoopCandidate> entries() const;

 private:
  mutable std::mutex mutex_;
  std::vector<LoopCandidate> entries_;
};

}  // namespace fdslam::pipeline
