#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <limits>
#include <mutex>

#include "fdslam/backend/backend_thread.hpp"
#include "fdslam/core/error.hpp"
#include "synthetic_ba.hpp"

namespace fdslam::backend {
namespace {

/// A solve function that blocks until opened (or cancelled), so tests can order events exactly.
class Gate {
 public:
  BaSummary solve(BaProblem&, const std::atomic<bool>* cancel) {
    std::unique_lock lock(mutex_);
    ++started_;
    changed_.notify_all();
    while (!open_ && !cancel->load()) changed_.wait_for(lock, std::chrono::milliseconds(1));
    BaSummary s;
    s.usable = open_;
    s.cancelled = !open_;
    return s;
  }
  void wait_started(int n) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return started_ >= n; });
  }
  void open() {
    const std::lock_guard lock(mutex_);
    open_ = true;
    changed_.notify_all();
  }
  BackendThread::SolveFunction function() {
    return
        [this](BaProblem& p, const BaConfig&, const std::atomic<bool>* cancel) { return solve(p, cancel); };
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  int started_ = 0;
  bool open_ = false;
};

BaProblem synthetic(unsigned seed, int points = 500) {
  testing::SyntheticOptions o;
  o.seed = seed;
  o.points = points;
  return testing::make_synthetic(o).problem;
}

TEST(BackendThread, SolvesTheLatestOfSeveralQuickSubmissions) {
  BackendThread backend;
  EXPECT_FALSE(backend.try_take_result().has_value());
  std::uint64_t last = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) last = backend.submit(synthetic(seed));
  backend.wait_idle();
  std::optional<BackendResult> r = backend.try_take_result();
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->ok()) << r->error;
  EXPECT_EQ(r->sequence, last);
  EXPECT_TRUE(r->summary.usable) << r->summary.report;
  EXPECT_EQ(r->summary.observation_inlier.size(), r->problem.observations.size());
  EXPECT_FALSE(backend.try_take_result().has_value());
  const BackendCounters c = backend.counters();
  EXPECT_EQ(c.submitted, 4u);
  EXPECT_GE(c.completed, 1u);
  EXPECT_EQ(c.completed + c.replaced, 4u);
  EXPECT_EQ(c.failed, 0u);
}

TEST(BackendThread, PendingProblemsAreReplacedByTheLatest) {
  Gate gate;
  BackendThread backend({}, gate.function());
  EXPECT_EQ(backend.submit(BaProblem{}), 1u);
  gate.wait_started(1);  // problem 1 is running; 2 and 3 are replaced while pending, 4 waits
  backend.submit(BaProblem{});
  backend.submit(BaProblem{});
  EXPECT_EQ(backend.submit(BaProblem{}), 4u);
  EXPECT_EQ(backend.counters().replaced, 2u);
  EXPECT_FALSE(backend.try_take_result().has_value());  // never waits for the running solve
  gate.open();
  backend.wait_idle();
  const BackendCounters c = backend.counters();
  EXPECT_EQ(c.completed, 2u);
  EXPECT_EQ(c.results_dropped, 1u);  // result 1 was not taken before result 4 arrived
  const std::optional<BackendResult> r = backend.try_take_result();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->sequence, 4u);
}

TEST(BackendThread, WorkerExceptionsComeBackAsErrors) {
  BackendThread backend;
  BaProblem bad = synthetic(1, 50);
  bad.T_world_keyframe[2].translation().z() = std::numeric_limits<double>::quiet_NaN();
  backend.submit(std::move(bad));
  backend.wait_idle();
  std::optional<BackendResult> r = backend.try_take_result();
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->ok());
  EXPECT_NE(r->error.find("T_world_keyframe[2] is not finite"), std::string::npos) << r->error;
  EXPECT_EQ(backend.counters().failed, 1u);

  BackendThread throwing(
      {}, [](BaProblem&, const BaConfig&, const std::atomic<bool>*) -> BaSummary { throw 42; });
  throwing.submit(BaProblem{});
  throwing.wait_idle();
  r = throwing.try_take_result();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->error, "unknown exception");
}

TEST(BackendThread, DestructorWithRunningAndPendingJobsReturns) {
  Gate gate;
  {
    BackendThread backend({}, gate.function());
    backend.submit(BaProblem{});
    gate.wait_started(1);
    backend.submit(BaProblem{});  // pending; the destructor discards it and cancels the gate's solve
  }
  // A real solve as well: the destructor cancels Ceres at its next iteration.
  BackendThread real;
  real.submit(synthetic(2, 3000));
  real.submit(synthetic(3, 3000));
}

TEST(BackendThread, InvalidConfigThrows) {
  BaConfig config;
  config.max_iterations = 0;
  EXPECT_THROW(BackendThread{config}, InputError);
}

}  // namespace
}  // namespace fdslam::backend
