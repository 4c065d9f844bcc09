#include "fdslam/backend/backend_thread.hpp"

#include <exception>
#include <utility>

namespace fdslam::backend {
namespace {

BaConfig validated(const BaConfig& config) {
  config.validate();
  return config;
}

}  // namespace

BackendThread::BackendThread(const BaConfig& config) : BackendThread(config, SolveFunction(&solve)) {}

BackendThread::BackendThread(const BaConfig& config, SolveFunction solve_function)
    : config_(validated(config)), solve_(std::move(solve_function)), worker_([this] { run(); }) {}

BackendThread::~BackendThread() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
    if (pending_) ++counters_.discarded;
    pending_.reset();
    cancel_ = true;
  }
  work_ready_.notify_all();
  idle_.notify_all();
  worker_.join();
}

std::uint64_t BackendThread::submit(BaProblem problem) {
  std::uint64_t sequence = 0;
  {
    const std::lock_guard lock(mutex_);
    sequence = next_sequence_++;
    ++counters_.submitted;
    if (pending_) ++counters_.replaced;
    pending_ = Job{sequence, std::move(problem)};
  }
  work_ready_.notify_one();
  return sequence;
}

std::optional<BackendResult> BackendThread::try_take_result() {
  const std::lock_guard lock(mutex_);
  std::optional<BackendResult> out = std::move(result_);
  result_.reset();
  return out;
}

void BackendThread::wait_idle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return stop_ || (!pending_ && !busy_); });
}

BackendCounters BackendThread::counters() const {
  const std::lock_guard lock(mutex_);
  return counters_;
}

void BackendThread::run() {
  while (std::optional<Job> job = next_job()) finish(execute(std::move(*job)));
}

std::optional<BackendThread::Job> BackendThread::next_job() {
  std::unique_lock lock(mutex_);
  work_ready_.wait(lock, [this] { return stop_ || pending_.has_value(); });
  if (stop_) return std::nullopt;
  std::optional<Job> job = std::move(pending_);
  pending_.reset();
  busy_ = true;
  return job;
}

/// Runs the solve outside the lock; exceptions become the result's error.
BackendResult BackendThread::execute(Job job) const {
  BackendResult result;
  result.sequence = job.sequence;
  result.problem = std::move(job.problem);
  try {
    result.summary = solve_(result.problem, config_, &cancel_);
  } catch (const std::exception& e) {
    result.error = e.what();
    if (result.error.empty()) result.error = "exception without a message";
  } catch (...) {
    result.error = "unknown exception";
  }
  return result;
}

void BackendThread::finish(BackendResult result) {
  {
    const std::lock_guard lock(mutex_);
    ++counters_.completed;
    if (!result.ok()) ++counters_.failed;
    if (result_) ++counters_.results_dropped;
    result_ = std::move(result);
    busy_ = false;
  }
  idle_.notify_all();
}

}  // namespace fdslam::backend
