#pragma once
// The background optimisation thread: one worker that runs backend::solve() on the latest submitted
// problem, so the tracking thread never waits for bundle adjustment.
//
// Latest wins, both ways: a problem submitted while another is pending (not yet started) replaces it, and a
// result not yet taken is replaced by a newer one. A running solve is never interrupted by submit(); the
// destructor cancels it (Ceres stops at its next iteration) and discards a pending problem.
//
// Thread-safety: every public member may be called from any thread (they lock one mutex); the worker holds
// the lock only to exchange jobs and results, never while solving, so submit() and try_take_result() do not
// wait for a solve.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "fdslam/backend/bundle_adjustment.hpp"

namespace fdslam::backend {

struct BackendResult {
  std::uint64_t sequence = 0;  ///< returned by the submit() of this problem (1, 2, ...)
  BaProblem problem;           ///< the submitted problem, solved (unchanged on error or when not usable)
  BaSummary summary;
  std::string error;  ///< empty on success, else the message of the exception the worker caught

  bool ok() const { return error.empty(); }
};

/// Monotonic counters. Once idle: submitted == completed + replaced + discarded.
struct BackendCounters {
  std::uint64_t submitted = 0;
  std::uint64_t completed = 0;        ///< solves that ran to the end (failed ones included)
  std::uint64_t failed = 0;           ///< of those, ended by an exception (result with an error)
  std::uint64_t replaced = 0;         ///< pending problems replaced by a newer submit() before they started
  std::uint64_t discarded = 0;        ///< pending at destruction
  std::uint64_t results_dropped = 0;  ///< results replaced by a newer one before try_take_result()
};

class BackendThread {
 public:
  /// The function the worker runs; the default is backend::solve. Tests inject one.
  using SolveFunction = std::function<BaSummary(BaProblem&, const BaConfig&, const std::atomic<bool>*)>;

  explicit BackendThread(const BaConfig& config = {});  ///< validates the config; starts the worker
  BackendThread(const BaConfig& config, SolveFunction solve_function);
  /// Discards a pending problem, cancels the running solve, joins the worker.
  ~BackendThread();
  BackendThread(const BackendThread&) = delete;
  BackendThread& operator=(const BackendThread&) = delete;

  /// Queues `problem` (replacing a pending one) and returns its sequence number; never waits for a solve.
  std::uint64_t submit(BaProblem problem);
  /// The latest result not yet taken, or nothing; never waits for a solve.
  std::optional<BackendResult> try_take_result();
  /// Blocks until nothing is pending or running (for tests and shutdown).
  void wait_idle();
  BackendCounters counters() const;

 private:
  struct Job {
    std::uint64_t sequence = 0;
    BaProblem problem;
  };
  void run();
  std::optional<Job> next_job();  ///< waits for a job; nothing when stopping
  BackendResult execute(Job job) const;
  void finish(BackendResult result);

  const BaConfig config_;
  const SolveFunction solve_;
  mutable std::mutex mutex_;
  std::condition_variable work_ready_;  ///< a job is pending or stop_ is set
  std::condition_variable idle_;        ///< the worker finished a job and none is pending
  std::optional<Job> pending_;
  std::optional<BackendResult> result_;
  BackendCounters counters_;
  std::uint64_t next_sequence_ = 1;
  bool busy_ = false;
  bool stop_ = false;
  std::atomic<bool> cancel_{false};
  std::thread worker_;  ///< last member: starts once the state above exists
};

}  // namespace fdslam::backend
