#pragma once
// A run's verdict: whether its outputs can be trusted, decided from what the run did, so that a
// run in which (nearly) every frame was lost never looks like a good one.
#include <cstddef>
#include <string>
#include <vector>

namespace fdslam::session {

/// What a finished (or stopped) run did.
struct RunFacts {
  std::size_t frames_selected = 0;  ///< frames the run was asked to process
  std::size_t frames_processed = 0;
  std::size_t frames_with_pose = 0;  ///< in trajectory.txt (tracked or relocalised, in an anchored sub-map)
  std::size_t frames_without_depth = 0;
  std::string
      stop_reason;  ///< why the run stopped before the end (a signal, a bad frame); "" when it did not
};

/// Thresholds of the verdict.
struct VerdictConfig {
  double min_pose_fraction = 0.5;  ///< of the processed frames; fewer with a pose: the run failed
};

enum class RunStatus { Ok, Failed, Interrupted };

struct RunVerdict {
  RunStatus status = RunStatus::Ok;
  std::vector<std::string> reasons;  ///< why it failed or stopped (empty when Ok)
  /// The process exit code: 0 ok, 3 failed, 4 interrupted (1 and 2 are the CLI's internal / input errors).
  int exit_code() const;
};

std::string to_string(RunStatus status);  ///< "ok", "failed", "interrupted" (stats.json `status`)

/// Failed when fewer than min_pose_fraction of the processed frames have a pose, or none has depth;
/// Interrupted (taking precedence) when the run stopped early, with the frame count and the stop reason
/// first; reasons name the numbers.
RunVerdict judge_run(const RunFacts& facts, const VerdictConfig& config = {});

}  // namespace fdslam::session
