#include "fdslam/session/run_verdict.hpp"

#include <spdlog/fmt/fmt.h>

#include "fdslam/core/name_table.hpp"

namespace fdslam::session {

int RunVerdict::exit_code() const {
  switch (status) {
    case RunStatus::Ok:
      return 0;
    case RunStatus::Failed:
      return 3;
    case RunStatus::Interrupted:
      return 4;
  }
  return 1;
}

std::string to_string(RunStatus status) {
  static constexpr NameTable<RunStatus, 3> kNames{
      {{RunStatus::Ok, "ok"}, {RunStatus::Failed, "failed"}, {RunStatus::Interrupted, "interrupted"}}};
  return name_of(kNames, status);
}

RunVerdict judge_run(const RunFacts& f, const VerdictConfig& c) {
  RunVerdict v;
  if (f.frames_processed == 0) {
    v.status = RunStatus::Failed;
    v.reasons.push_back("no frame was processed");
  } else if (f.frames_without_depth == f.frames_processed) {
    v.status = RunStatus::Failed;
    v.reasons.push_back(
        fmt::format("none of the {} frames has valid depth in range (check --depth-scale "
                    "and the depth images)",
                    f.frames_processed));
  } else {
    const double fraction = double(f.frames_with_pose) / double(f.frames_processed);
    if (fraction < c.min_pose_fraction) {
      v.status = RunStatus::Failed;
      v.reasons.push_back(
          fmt::format("only {} of {} frames ({:.1f} %) have a pose, under the {:.0f} % a usable run needs "
                      "(lost_frames.txt "
                      "says why; 'fdslam info' checks the depth scale and intrinsics)",
                      f.frames_with_pose, f.frames_processed, 100.0 * fraction, 100.0 * c.min_pose_fraction));
    }
  }
  if (!f.stop_reason.empty()) {
    v.status = RunStatus::Interrupted;
    v.reasons.insert(
        v.reasons.begin(),
        {fmt::format("stopped after {} of {} frames", f.frames_processed, f.frames_selected), f.stop_reason});
  }
  return v;
}

}  // namespace fdslam::session
