#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli_test_util.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/session/run_verdict.hpp"
#include "fdslam/session/signals.hpp"
#include "test_data.hpp"

namespace fdslam::app {
namespace {

using namespace fdslam::session;  // NOLINT: the verdict and the stop request are the session library's

TEST(RunVerdict, FailsUnderHalfThePosesOrWithoutDepthAndInterruptedTakesPrecedence) {
  RunFacts f;
  f.frames_selected = f.frames_processed = 100;
  f.frames_with_pose = 50;
  EXPECT_EQ(judge_run(f).status, RunStatus::Ok);
  EXPECT_EQ(judge_run(f).exit_code(), 0);
  f.frames_with_pose = 49;
  RunVerdict v = judge_run(f);
  EXPECT_EQ(v.status, RunStatus::Failed);
  EXPECT_EQ(v.exit_code(), 3);
  ASSERT_EQ(v.reasons.size(), 1u);
  EXPECT_NE(v.reasons[0].find("only 49 of 100 frames (49.0 %) have a pose"), std::string::npos)
      << v.reasons[0];
  f.frames_with_pose = 0;
  f.frames_without_depth = 100;
  EXPECT_NE(judge_run(f).reasons[0].find("none of the 100 frames has valid depth"), std::string::npos);
  f.frames_processed = 0;
  EXPECT_EQ(judge_run(f).status, RunStatus::Failed);
  f.frames_processed = 40;
  f.frames_without_depth = 0;
  f.frames_with_pose = 40;
  f.stop_reason = "stopped by signal 2 (Ctrl-C)";
  v = judge_run(f);
  EXPECT_EQ(v.status, RunStatus::Interrupted);
  EXPECT_EQ(v.exit_code(), 4);
  EXPECT_EQ(v.reasons[0], "stopped after 40 of 100 frames");
  EXPECT_EQ(to_string(RunStatus::Failed), "failed");
}

extern "C" void ignore_signal(int) {}

// While a StopRequest lives, SIGINT sets its flag instead of killing; afterwards the previous handler is
// back.
TEST(StopRequest, CatchesSigintAndRestoresTheHandler) {
  struct sigaction mine {
  }, seen{};
  mine.sa_handler = ignore_signal;
  sigemptyset(&mine.sa_mask);
  struct sigaction before {};
  sigaction(SIGINT, &mine, &before);
  {
    const StopRequest stop;
    EXPECT_FALSE(stop.requested());
    std::raise(SIGINT);
    EXPECT_TRUE(stop.requested());
    EXPECT_EQ(stop.signal(), SIGINT);
  }
  sigaction(SIGINT, nullptr, &seen);
  EXPECT_EQ(seen.sa_handler, &ignore_signal);
  sigaction(SIGINT, &before, nullptr);
}

// Ctrl-C in the middle of a run: it stops after the current frame and writes the frames so far (exit 4,
// status interrupted, no mesh). The signal is sent once timing.csv shows that 100 frames are done.
TEST(RunCommand, CtrlCStopsTheRunAndKeepsWhatItHad) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq", out = tmp / "out";
  ASSERT_EQ(
      testing::cli({"synth", seq, "--first", "400", "--width", "160", "--height", "120", "--noise", "off"}),
      0);
  struct sigaction mine {
  }, before{};
  mine.sa_handler = ignore_signal;  // a signal that arrives after the run must not kill the test
  sigemptyset(&mine.sa_mask);
  sigaction(SIGINT, &mine, &before);
  std::atomic<bool> done{false};
  std::thread interrupter([&] {
    while (!done && !std::filesystem::exists(out + "/timing.csv"))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (!done) kill(getpid(), SIGINT);
  });
  std::string text, err;
  const int rc = testing::cli({"run", seq, "--out", out, "--no-backend"}, &text, &err);
  done = true;
  interrupter.join();
  sigaction(SIGINT, &before, nullptr);
  EXPECT_EQ(rc, 4) << text << err;
  EXPECT_NE(text.find("RUN INTERRUPTED"), std::string::npos) << text;
  EXPECT_NE(text.find("Ctrl-C"), std::string::npos) << text;
  std::ifstream in(out + "/stats.json");
  const auto stats = nlohmann::json::parse(in);
  EXPECT_EQ(stats["status"], "interrupted");
  const std::size_t frames = stats["frames"].get<std::size_t>();
  EXPECT_GE(frames, 100u);
  EXPECT_LT(frames, 400u);
  const double posed = stats["tracked_fraction"].get<double>() * static_cast<double>(frames);
  EXPECT_EQ(io::read_tum_trajectory(out + "/trajectory.txt").size(), static_cast<std::size_t>(posed + 0.5));
  EXPECT_FALSE(std::filesystem::exists(out + "/mesh.ply"));
}

}  // namespace
}  // namespace fdslam::app
