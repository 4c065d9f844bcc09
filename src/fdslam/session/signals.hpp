#pragma once
// A stop request by SIGINT (Ctrl-C) or SIGTERM (a timeout, a job scheduler) while a long command runs: the
// command finishes the current item and writes what it has. A second signal kills the process as usual.

namespace fdslam::session {

/// While alive, SIGINT and SIGTERM set a flag instead of killing the process (once each; the handlers
/// reset to the default on delivery). Restores the previous handlers when destroyed. One at a time.
class StopRequest {
 public:
  StopRequest();
  ~StopRequest();
  StopRequest(const StopRequest&) = delete;
  StopRequest& operator=(const StopRequest&) = delete;
  bool requested() const;  ///< a signal arrived since construction
  int signal() const;      ///< which (0 when none)
};

}  // namespace fdslam::session
