// Bounded memory: closed sub-maps are kept compact and spilled to disk past the budget, the readers get
// them back whole, and a run with it is the run without it (the codec is lossless).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "fdslam/core/error.hpp"
#include "fdslam/eval/trajectory_error.hpp"
#include "fdslam/pipeline/map_memory.hpp"
#include "fdslam/pipeline/system.hpp"
#include "synthetic_sequence.hpp"
#include "test_data.hpp"

namespace fdslam::pipeline {
namespace {

using State = map::VolumeHandle::State;

/// n sub-maps of the sequence's frames 0, 10, ...: each a volume of its frame and its keyframe images.
std::vector<SubmapStorage> some_submaps(const SyntheticSequence& seq, std::size_t n) {
  std::vector<SubmapStorage> submaps;
  for (std::size_t k = 0; k < n; ++k) {
    map::TsdfVolume v(small_config().tsdf);
    const RgbdFrame f = seq.frame(10 * k);
    v.integrate(f.depth, f.colour, seq.camera(), Pose::Identity());
    submaps.push_back({std::make_shared<map::VolumeHandle>(std::move(v)),
                       std::make_shared<KeyframeImages>(f.colour.clone(), f.depth.clone())});
  }
  return submaps;
}

TEST(MapMemory, TheColdSubmapsAreCompactedAndSpilledOnlyPastTheBudget) {
  const SyntheticSequence seq(false);
  const auto submaps = some_submaps(seq, 4);
  const std::vector<bool> warm = {false, false, true, true};
  {
    MapMemoryConfig config;
    config.budget_mb = 1e6;  // never reached
    MapMemory memory(config);
    ASSERT_TRUE(memory.update(submaps, warm));
    memory.wait();
    const MapMemoryReport r = memory.report(submaps);
    EXPECT_EQ(r.resident, 2u);
    EXPECT_EQ(r.compact, 2u);
    EXPECT_EQ(r.on_disk, 0u);
    EXPECT_EQ(r.compactions, 2u);
    EXPECT_EQ(submaps[0].volume->state(), State::Compact);
    EXPECT_EQ(submaps[3].volume->state(), State::Resident);
    EXPECT_EQ(submaps[0].keyframe->state(), KeyframeImages::State::Compact) << "with its volume";
    EXPECT_EQ(submaps[3].keyframe->state(), KeyframeImages::State::Resident);
  }
  fdslam::testing::TempDir tmp;
  MapMemoryConfig config;
  config.budget_mb = 1.0;  // under any process's resident set: every cold sub-map goes to disk
  config.spill_folder = tmp / "spill";
  {
    MapMemory memory(config);
    ASSERT_TRUE(memory.update(submaps, warm));
    memory.wait();
    const MapMemoryReport r = memory.report(submaps);
    EXPECT_EQ(r.on_disk, 2u);
    EXPECT_EQ(r.spills, 2u);
    EXPECT_TRUE(r.error.empty()) << r.error;
    std::size_t files = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(tmp / "spill"))
      files += e.is_regular_file();
    EXPECT_EQ(files, 4u) << "two volumes and their keyframes";
    EXPECT_EQ(submaps[1].keyframe->state(), KeyframeImages::State::OnDisk);
    const RgbdFrame f = seq.frame(10);
    const KeyframeImages::Images back = submaps[1].keyframe->get();
    EXPECT_EQ(cv::norm(back.colour, f.colour, cv::NORM_INF), 0.0) << "lossless";
    EXPECT_EQ(cv::norm(back.depth, f.depth, cv::NORM_INF), 0.0) << "lossless";
    EXPECT_EQ(submaps[0].volume->memory_bytes(), 0u);
    EXPECT_GT(submaps[1].volume->pin()->num_blocks(), 100u) << "back from disk";
    // A sub-map that becomes warm again (tracked against) stays resident once read.
    ASSERT_TRUE(memory.update(submaps, {true, false, true, true}));
    memory.wait();
    (void)submaps[0].volume->pin();
    EXPECT_EQ(submaps[0].volume->state(), State::Resident);
  }
}

// Between sub-map changes the process grows; the system asks should_spill() each frame and hands the same
// set over again when a compact sub-map could still go to disk.
TEST(MapMemory, ShouldSpillOnlyOverTheBudgetWithACompactSubmapLeft) {
  const SyntheticSequence seq(false);
  const auto submaps = some_submaps(seq, 3);
  const std::vector<bool> warm = {false, true, true};
  fdslam::testing::TempDir tmp;
  MapMemoryConfig config;
  config.spill_folder = tmp / "spill";
  config.budget_mb = 1e6;  // never reached
  {
    MapMemory memory(config);
    ASSERT_TRUE(memory.update(submaps, warm));
    memory.wait();
    ASSERT_EQ(submaps[0].volume->state(), State::Compact);
    EXPECT_FALSE(memory.should_spill(submaps)) << "under the budget";
    EXPECT_EQ(memory.report(submaps).short_of_budget, 0u);
  }
  config.budget_mb = 0.0;  // never spill
  EXPECT_FALSE(MapMemory(config).should_spill(submaps));
  config.budget_mb = 1.0;  // under any process's resident set
  MapMemory memory(config);
  EXPECT_TRUE(memory.should_spill(submaps)) << "over the budget, sub-map 0 compact";
  ASSERT_TRUE(memory.update(submaps, warm));
  memory.wait();
  EXPECT_EQ(submaps[0].volume->state(), State::OnDisk);
  EXPECT_FALSE(memory.should_spill(submaps)) << "nothing compact left to spill";
  EXPECT_EQ(memory.report(submaps).short_of_budget, 1u) << "1 MB cannot be kept";
}

TEST(MapMemory, ASpillFolderThatCannotBeMadeIsReportedAndTheSubmapsStayCompact) {
  const SyntheticSequence seq(false);
  const auto submaps = some_submaps(seq, 2);
  fdslam::testing::TempDir tmp;
  std::ofstream(tmp / "file") << "x";
  MapMemoryConfig config;
  config.budget_mb = 1.0;
  config.spill_folder = tmp / "file/spill";
  MapMemory memory(config);
  ASSERT_TRUE(memory.update(submaps, {false, true}));
  memory.wait();
  const MapMemoryReport r = memory.report(submaps);
  EXPECT_NE(r.error.find(tmp / "file/spill"), std::string::npos) << r.error;
  EXPECT_EQ(submaps[0].volume->state(), State::Compact);
  EXPECT_GT(submaps[0].volume->pin()->num_blocks(), 100u);
}

TEST(MapMemory, BadConfigIsAnInputError) {
  MapMemoryConfig c;
  c.budget_mb = -1.0;
  EXPECT_THROW(c.validate(), InputError);
  c = {};
  c.keep_recent = -1;
  EXPECT_THROW(MapMemory{c}, InputError);
}

std::vector<io::StampedPose> ground_truth(const SyntheticSequence& seq, std::size_t n) {
  std::vector<std::size_t> frames(n);
  for (std::size_t i = 0; i < n; ++i) frames[i] = i;
  return ground_truth_of(seq, frames);
}

void expect_same_voxels(const map::TsdfVolume& a, const map::TsdfVolume& b) {
  ASSERT_EQ(a.num_blocks(), b.num_blocks());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.num_blocks(); ++i) {
    const std::int32_t other = b.find_block(a.pool().coord(std::int32_t(i)));
    differ += other < 0 || std::memcmp(&a.pool().block(std::int32_t(i)), &b.pool().block(other),
                                       sizeof(map::VoxelBlock)) != 0;
  }
  EXPECT_EQ(differ, 0u) << "blocks that differ";
}

// The synthetic loop in sub-maps 20 cm apart, all in memory and then with one recent sub-map kept and a
// budget every process is over (each cold sub-map goes to disk): without the back-end the runs are the same
// bit for bit (poses and fused map); with it (it verifies loops against the spilled sub-maps) the same to
// its thread timing.
TEST(MapMemory, ARunWithCompactAndSpilledSubmapsIsTheRunWithout) {
  const SyntheticSequence seq(false);
  const std::size_t n = 80;
  fdslam::testing::TempDir tmp;
  for (const bool backend : {false, true}) {
    std::vector<io::StampedPose> trajectory[2];
    std::optional<map::TsdfVolume> fused[2];
    for (const bool bounded : {false, true}) {
      PipelineConfig config = small_config();
      config.submaps.max_translation = 0.2;
      config.use_backend = backend;
      config.map_memory.compact = bounded;
      config.map_memory.budget_mb = 1.0;
      config.map_memory.keep_recent = 1;
      config.map_memory.spill_folder = tmp / "spill";
      MapMemoryReport report;
      {
        System system(config, seq.camera());
        std::size_t most_on_disk = 0;
        for (std::size_t i = 0; i < n; ++i) {
          system.process(seq.frame(i));
          most_on_disk = std::max(most_on_disk, system.map_memory_report().on_disk);
        }
        system.finish();  // waits for the policy's last task
        report = system.map_memory_report();
        most_on_disk = std::max(most_on_disk, report.on_disk);
        ASSERT_GE(system.submaps().size(), 5u);
        if (bounded) {
          EXPECT_GE(most_on_disk, system.submaps().size() - 3) << "all but the active and recent ones";
          EXPECT_GT(report.spills, 0u);
          EXPECT_TRUE(report.error.empty()) << report.error;
          EXPECT_EQ(system.submaps()[0].keyframe.images->state(), KeyframeImages::State::OnDisk)
              << "the keyframe goes with its volume";
        } else {
          EXPECT_EQ(report.resident, system.submaps().size());
        }
        if (backend) {
          EXPECT_TRUE(system.backend_errors().empty());
        }
        trajectory[bounded] = system.trajectory();
        fused[bounded] = system.fuse_global();
      }
      EXPECT_TRUE(!std::filesystem::exists(tmp / "spill") || std::filesystem::is_empty(tmp / "spill"))
          << "the run's spill folder goes with it";
    }
    ASSERT_EQ(trajectory[0].size(), n);
    ASSERT_EQ(trajectory[1].size(), n);
    double most = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      most = std::max(most, (trajectory[0][i].T_world_camera.translation() -
                             trajectory[1][i].T_world_camera.translation())
                                .norm());
    const double ate = eval::evaluate_ate(ground_truth(seq, n), trajectory[1]).translation.rmse;
    std::printf("back-end %d: largest difference %.3g m, ATE with bounded memory %.4f m\n", int(backend),
                most, ate);
    EXPECT_LT(ate, 0.01);
    if (backend) {
      EXPECT_LT(most, 0.002);
    } else {
      EXPECT_LT(most, 1e-9) << "the same to rounding (the tracker's parallel sums)";
      expect_same_voxels(*fused[0], *fused[1]);
    }
  }
}

}  // namespace
}  // namespace fdslam::pipeline
