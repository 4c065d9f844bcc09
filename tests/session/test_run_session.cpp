// A run through the session library, without the CLI: what it returns is what it wrote, an observer can
// stop it with its outputs kept, and bad input is refused before any output is touched. Synthetic loop,
// 320x240, exact ground truth.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fdslam/core/error.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/session/run_session.hpp"
#include "fdslam/sim/sequence.hpp"
#include "test_data.hpp"

namespace fdslam::session {
namespace {

/// The first `frames` frames of the synthetic loop, noise-free, at 320x240.
std::string synthetic_sequence(const fdslam::testing::TempDir& tmp, std::size_t frames) {
  sim::SynthConfig c;
  c.first_frames = frames;
  c.width = 320;
  c.height = 240;
  c.noise = false;
  sim::write_sequence(tmp / "seq", c);
  return tmp / "seq";
}

RunConfig coarse_config() {
  RunConfig c;
  c.pipeline.tsdf.voxel_size = 0.02;  // keeps the test fast
  c.pipeline.tsdf.truncation = 0.08;
  c.pipeline.use_backend = false;
  c.config_text = [](const pipeline::PipelineConfig& p) {
    return "voxel_size: " + std::to_string(p.tsdf.voxel_size) + "\n";
  };
  return c;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(RunSession, WhatARunReturnsIsWhatItWrote) {
  const fdslam::testing::TempDir tmp;
  RunSettings settings;
  settings.dataset = synthetic_sequence(tmp, 30);
  settings.out_dir = tmp / "out";
  std::size_t started = 0, done = 0, finished = 0;
  RunObserver observer;
  observer.tracking_started = [&](std::size_t n) { started = n; };
  observer.frame_done = [&](std::size_t i, const std::string&) { done = i; };
  observer.tracking_finished = [&] { ++finished; };
  const RunResult r = run_session(settings, coarse_config(), observer);
  EXPECT_EQ(r.verdict.status, RunStatus::Ok);
  EXPECT_EQ(r.verdict.exit_code(), 0);
  EXPECT_EQ(started, 30u);
  EXPECT_EQ(done, 30u);
  EXPECT_EQ(finished, 1u);
  ASSERT_EQ(r.frames.size(), 30u);
  ASSERT_EQ(r.trajectory.size(), 30u);
  const auto written = io::read_tum_trajectory(settings.out_dir + "/trajectory.txt");
  ASSERT_EQ(written.size(), r.trajectory.size());
  for (std::size_t i = 0; i < written.size(); ++i)
    EXPECT_NEAR(written[i].timestamp, r.trajectory[i].timestamp, 1e-6);
  ASSERT_TRUE(r.evaluation && r.evaluation->ate);
  EXPECT_LT(r.evaluation->ate->translation.rmse, 0.01);
  EXPECT_EQ(r.stats.dump(2) + "\n", read(settings.out_dir + "/stats.json"));
  EXPECT_EQ(r.stats["status"], "ok");
  EXPECT_TRUE(r.mesh_written);
  EXPECT_TRUE(std::filesystem::exists(settings.out_dir + "/mesh.ply"));
  EXPECT_EQ(read(settings.out_dir + "/config.yaml"), "voxel_size: 0.020000\n") << "the caller's config text";
  EXPECT_TRUE(r.report_path.empty()) << "not asked for";
}

// A stop asked for by the caller ends the run like a signal: interrupted (exit 4), every output of the
// frames so far but the mesh.
TEST(RunSession, AnObserverCanStopTheRunAndItsOutputsAreKept) {
  const fdslam::testing::TempDir tmp;
  RunSettings settings;
  settings.dataset = synthetic_sequence(tmp, 30);
  settings.out_dir = tmp / "out";
  std::size_t done = 0;
  RunObserver observer;
  observer.frame_done = [&](std::size_t i, const std::string&) { done = i; };
  observer.stop = [&] { return done >= 10 ? std::string("asked to stop") : std::string(); };
  const RunResult r = run_session(settings, coarse_config(), observer);
  EXPECT_EQ(r.verdict.status, RunStatus::Interrupted);
  EXPECT_EQ(r.verdict.exit_code(), 4);
  ASSERT_FALSE(r.verdict.reasons.empty());
  bool named = false;
  for (const std::string& reason : r.verdict.reasons)
    named |= reason.find("asked to stop") != std::string::npos;
  EXPECT_TRUE(named) << "the reason is the observer's";
  EXPECT_EQ(r.frames.size(), 10u);
  EXPECT_EQ(io::read_tum_trajectory(settings.out_dir + "/trajectory.txt").size(), 10u);
  EXPECT_FALSE(r.mesh_written);
  EXPECT_FALSE(std::filesystem::exists(settings.out_dir + "/mesh.ply"));
  EXPECT_EQ(r.stats["status"], "interrupted");
}

// A run that wrote its report can be run again into the same folder: the report is one of its outputs.
TEST(RunSession, ARunWithItsReportIsReplacedByTheNext) {
  const fdslam::testing::TempDir tmp;
  RunSettings settings;
  settings.dataset = synthetic_sequence(tmp, 10);
  settings.out_dir = tmp / "out";
  settings.mesh = false;
  settings.report = true;
  const RunResult first = run_session(settings, coarse_config());
  ASSERT_FALSE(first.report_path.empty());
  EXPECT_TRUE(std::filesystem::exists(first.report_path));
  settings.report = false;
  const RunResult second = run_session(settings, coarse_config());
  EXPECT_EQ(second.verdict.status, RunStatus::Ok);
  EXPECT_FALSE(std::filesystem::exists(settings.out_dir + "/report.html")) << "the earlier run's report went";
}

TEST(RunSession, BadInputIsRefusedBeforeAnyOutput) {
  const fdslam::testing::TempDir tmp;
  RunSettings settings;
  settings.dataset = synthetic_sequence(tmp, 3);
  settings.out_dir = settings.dataset;
  EXPECT_THROW(run_session(settings, coarse_config()), InputError) << "the data set's own folder";
  settings.out_dir = tmp / "out";
  RunConfig localise = coarse_config();
  localise.pipeline.localise_only = true;
  EXPECT_THROW(run_session(settings, localise), InputError) << "localising without a map";
  RunConfig coarse_voxels = coarse_config();
  coarse_voxels.pipeline.tsdf.voxel_size = -0.01;
  EXPECT_THROW(run_session(settings, coarse_voxels), InputError) << "a TSDF setting that cannot work";
  settings.dataset = tmp / "missing";
  EXPECT_THROW(run_session(settings, coarse_config()), InputError);
  EXPECT_FALSE(std::filesystem::exists(settings.out_dir));
}

}  // namespace
}  // namespace fdslam::session
