#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_test_util.hpp"
#include "fdslam/app/command.hpp"
#include "fdslam/app/config.hpp"
#include "fdslam/io/ply.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/pipeline/map_archive.hpp"
#include "test_data.hpp"

namespace fdslam::app {
namespace {

using testing::cli;
using testing::read_json;
using testing::read_text;

TEST(RunCommand, WritesEveryOutputOnASyntheticSequence) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq", out = tmp / "out";
  ASSERT_EQ(cli({"synth", seq, "--first", "40", "--width", "320", "--height", "240", "--noise", "off"}), 0);
  // A coarse config keeps this fast: 2 cm voxels.
  { std::ofstream(tmp / "c.yaml") << "pipeline:\n  tsdf:\n    voxel_size: 0.02\n    truncation: 0.08\n"; }
  std::string text, err;
  ASSERT_EQ(cli({"-c", tmp / "c.yaml", "run", seq, "--out", out}, &text, &err), 0) << err;
  for (const char* file : {"trajectory.txt", "lost_frames.txt", "mesh.ply", "submaps.txt", "timing.csv",
                           "stats.json", "config.yaml"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  // The resolved config: the file's voxel size, and the photometric term kept (synth colour is registered).
  const AppConfig resolved = load_config(out + "/config.yaml");
  EXPECT_EQ(resolved.pipeline.tsdf.voxel_size, 0.02);
  EXPECT_EQ(resolved.pipeline.tracker.photometric_weight,
            pipeline::PipelineConfig{}.tracker.photometric_weight);
  EXPECT_EQ(io::read_tum_trajectory(out + "/trajectory.txt").size(), 40u);
  // timing.csv: a header and one row per frame, every row as many fields as the header, frames 0..39 in
  // order, none lost; submaps.txt: one anchored line per sub-map.
  std::istringstream timing(read_text(out + "/timing.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(timing, line));
  const auto fields = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  const auto header_fields = fields(line);
  EXPECT_EQ(line.rfind("frame,timestamp,submap,lost,", 0), 0u) << line;
  int rows = 0;
  while (std::getline(timing, line)) {
    EXPECT_EQ(fields(line), header_fields) << line;
    EXPECT_EQ(line.rfind(std::to_string(rows) + ",", 0), 0u) << line;
    std::istringstream row(line);
    std::string field;
    for (int k = 0; k < 4; ++k) std::getline(row, field, ',');
    EXPECT_EQ(field, "0") << "lost: " << line;
    // The last three fields: RSS now, peak RSS so far and the sub-maps' memory (MB), all after the frame.
    std::vector<double> tail;
    while (std::getline(row, field, ',')) tail.push_back(std::stod(field));
    ASSERT_GE(tail.size(), 3u) << line;
    const double rss = tail[tail.size() - 3], peak = tail[tail.size() - 2], map = tail.back();
    EXPECT_GT(rss, 10.0) << line;
    EXPECT_LE(rss, peak + 0.1) << line;  // printed to 0.1 MB
    EXPECT_GT(map, 0.0) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 40);
  std::istringstream submaps(read_text(out + "/submaps.txt"));
  int submap_lines = 0;
  while (std::getline(submaps, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    int id = -1, first = -1, last = -1, started_lost = -1, anchored = -1;
    double stamp = 0.0;
    f >> id >> first >> last >> stamp >> started_lost >> anchored;
    EXPECT_EQ(id, submap_lines);
    EXPECT_LE(first, last);
    EXPECT_EQ(started_lost, 0);
    EXPECT_EQ(anchored, 1);
    ++submap_lines;
  }
  EXPECT_GT(io::read_ply(out + "/mesh.ply").triangles.size(), 1000u);

  const auto stats = read_json(out + "/stats.json");
  for (const char* key :
       {"frames", "submaps", "lost_frames", "fps", "peak_rss_mb", "ate_rmse", "rpe_trans_rmse"})
    EXPECT_TRUE(stats.contains(key)) << key;
  EXPECT_FALSE(stats.contains("drift_per_metre")) << "40 frames travel less than 1 m";
  ASSERT_TRUE(stats.contains("peak_rss_mb_before_evaluation"));
  EXPECT_GT(stats["peak_rss_mb_before_evaluation"].get<double>(), 0.0);
  EXPECT_LE(stats["peak_rss_mb_before_evaluation"].get<double>(), stats["peak_rss_mb"].get<double>());
  EXPECT_GT(stats["global_map_memory_mb"].get<double>(), 0.0);
  EXPECT_EQ(stats["frames"], 40);
  EXPECT_EQ(stats["submaps"], submap_lines);
  EXPECT_EQ(stats["status"], "ok");
  EXPECT_EQ(stats["lost_frames"], 0);
  EXPECT_LT(stats["ate_rmse"].get<double>(), 0.01);
  ASSERT_TRUE(stats.contains("reconstruction"));  // synth sequences ship their ground-truth mesh
  // Mean distance of the mesh to the truth at 2 cm voxels over 40 frames (ICL-NUIM's accuracy): 0.0196 m
  // before the first-colour fix of session 14, 0.0209 after it (the ATE fell, 1.5 -> 1.3 mm; the mean is
  // dominated by the voxel-scale edges of the mesh). A misaligned mesh is several times farther.
  EXPECT_LT(stats["reconstruction"]["mean"].get<double>(), 0.025);
  EXPECT_NE(text.find("ATE rmse"), std::string::npos) << text;
  ASSERT_TRUE(stats.contains("backend"));  // on by default
  EXPECT_EQ(stats["backend"]["keyframes"], stats["submaps"]);
  EXPECT_TRUE(stats["backend"]["errors"].empty());
}

// --frames and --stride select frames; frames of a blackout are lost for want of depth, listed in
// lost_frames.txt and left out of trajectory.txt and the tracked fraction.
TEST(RunCommand, SelectsFramesAndListsTheLostOnes) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq", out = tmp / "out";
  ASSERT_EQ(cli({"synth", seq, "--first", "40", "--width", "320", "--height", "240", "--noise", "off",
                 "--blackout", "20:24"}),
            0);
  { std::ofstream(tmp / "c.yaml") << "pipeline:\n  tsdf:\n    voxel_size: 0.02\n    truncation: 0.08\n"; }
  std::string text, err;
  ASSERT_EQ(cli({"-c", tmp / "c.yaml", "run", seq, "--out", out, "--no-mesh", "--frames", "0:10,18:40",
                 "--stride", "2"},
                &text, &err),
            0)
      << err;
  const auto stats = read_json(out + "/stats.json");
  EXPECT_EQ(stats["frames"], 16);      // 0, 2, .., 8 and 18, 20, .., 38
  EXPECT_EQ(stats["lost_frames"], 2);  // 20 and 22
  EXPECT_DOUBLE_EQ(stats["tracked_fraction"].get<double>(), 14.0 / 16.0);
  EXPECT_EQ(io::read_tum_trajectory(out + "/trajectory.txt").size(), 14u);
  EXPECT_LT(stats["ate_rmse"].get<double>(), 0.01);
  EXPECT_NE(text.find("tracked fraction 0.875"), std::string::npos) << text;
  const std::string lost = read_text(out + "/lost_frames.txt");
  EXPECT_NE(lost.find("\n20 "), std::string::npos) << lost;
  EXPECT_NE(lost.find(" no-depth 0\n"), std::string::npos) << lost;
  EXPECT_NE(cli({"run", seq, "--out", out, "--frames", "10:5"}, nullptr, &err), 0);
  EXPECT_NE(err.find("'10:5': is empty"), std::string::npos) << err;
  EXPECT_NE(cli({"synth", tmp / "x", "--blackout", "5"}, nullptr, &err), 0);
  EXPECT_NE(err.find("--blackout '5': expected BEGIN:END"), std::string::npos) << err;
}

// A run that knows too few poses for an ATE still writes its outputs and says why the ATE is missing; with
// 2 of 12 frames posed it is a failed run: exit code 3, a RUN FAILED line, stats.json status "failed".
TEST(RunCommand, ARunWithTooFewKnownPosesStillWritesItsOutputs) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq", out = tmp / "out";
  ASSERT_EQ(cli({"synth", seq, "--first", "12", "--width", "320", "--height", "240", "--noise", "off",
                 "--blackout", "2:12"}),
            0);
  std::string text, err;
  ASSERT_EQ(cli({"run", seq, "--out", out, "--no-mesh"}, &text, &err), 3) << err;
  EXPECT_NE(text.find("RUN FAILED: only 2 of 12 frames (16.7 %) have a pose"), std::string::npos) << text;
  const auto stats = read_json(out + "/stats.json");
  EXPECT_EQ(stats["status"], "failed");
  EXPECT_EQ(stats["frames_without_depth"], 10);
  EXPECT_EQ(stats["lost_frames"], 10);
  EXPECT_FALSE(stats.contains("ate_rmse"));
  ASSERT_TRUE(stats.contains("ate_not_computed"));
  EXPECT_NE(stats["ate_not_computed"].get<std::string>().find("only 2 frames have a pose"), std::string::npos)
      << stats["ate_not_computed"];
  EXPECT_EQ(stats["false_loops"], 0);  // the ground-truth checks ran
  EXPECT_NE(text.find("ATE not computed"), std::string::npos) << text;
  EXPECT_EQ(io::read_tum_trajectory(out + "/trajectory.txt").size(), 2u);
}

// Every frame without depth (all-zero depth images): a failed run that says why.
TEST(RunCommand, ARunWithoutAnyDepthFails) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq", out = tmp / "out";
  ASSERT_EQ(cli({"synth", seq, "--first", "6", "--width", "160", "--height", "120", "--noise", "off"}), 0);
  for (const auto& e : std::filesystem::directory_iterator(seq + "/depth"))
    ASSERT_TRUE(cv::imwrite(e.path().string(), cv::Mat::zeros(120, 160, CV_16UC1)));
  std::string text, err;
  EXPECT_EQ(cli({"run", seq, "--out", out}, &text, &err), 3) << err;
  EXPECT_NE(text.find("RUN FAILED: none of the 6 frames has valid depth"), std::string::npos) << text;
  EXPECT_NE(err.find("exit code 3"), std::string::npos) << err;
  EXPECT_EQ(read_json(out + "/stats.json")["status"], "failed");
}

// A good run says ok in stats.json; a second run into the same folder replaces the first's files as a whole
// (no stale mesh.ply from the first) and says so; folders that are not a run's, files and "" are refused
// before any work.
TEST(RunCommand, TheOutputFolderHoldsOneRun) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq", out = tmp / "out";
  ASSERT_EQ(cli({"synth", seq, "--first", "8", "--width", "160", "--height", "120", "--noise", "off"}), 0);
  std::string text, err;
  ASSERT_EQ(cli({"run", seq, "--out", out}, &text, &err), 0) << err;
  EXPECT_EQ(read_json(out + "/stats.json")["status"], "ok");
  ASSERT_TRUE(std::filesystem::exists(out + "/mesh.ply"));
  ASSERT_EQ(cli({"run", seq, "--out", out, "--no-mesh"}, &text, &err), 0) << err;
  EXPECT_FALSE(std::filesystem::exists(out + "/mesh.ply")) << "a stale mesh of the first run";
  EXPECT_NE(err.find("replacing the earlier run in " + out), std::string::npos) << err;

  const std::string foreign = tmp / "foreign";
  std::filesystem::create_directories(foreign);
  { std::ofstream(foreign + "/notes.txt") << "mine\n"; }
  EXPECT_EQ(cli({"run", seq, "--out", foreign}, nullptr, &err), 2);
  EXPECT_NE(err.find("holds files that are not an fdslam run's (notes.txt)"), std::string::npos) << err;
  EXPECT_TRUE(std::filesystem::exists(foreign + "/notes.txt"));
  EXPECT_EQ(cli({"run", seq, "--out", foreign + "/notes.txt"}, nullptr, &err), 2);
  EXPECT_NE(err.find("is a file, not a folder"), std::string::npos) << err;
  EXPECT_EQ(cli({"run", seq, "--out", ""}, nullptr, &err), 2);
  EXPECT_NE(err.find("--out is empty"), std::string::npos) << err;
  EXPECT_EQ(cli({"run", seq, "--out", "/proc/fdslam_out"}, nullptr, &err), 2);
  EXPECT_NE(err.find("/proc/fdslam_out: cannot create the folder"), std::string::npos) << err;
}

// A corrupt image in the middle stops the run there with the outputs of the frames before it (exit 4,
// status "interrupted", the file named); --skip-bad-frames skips and counts it instead.
TEST(RunCommand, ABadFrameStopsTheRunWithItsOutputsOrIsSkipped) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq", out = tmp / "out";
  ASSERT_EQ(cli({"synth", seq, "--first", "10", "--width", "160", "--height", "120", "--noise", "off"}), 0);
  std::vector<std::filesystem::path> depth;
  for (const auto& e : std::filesystem::directory_iterator(seq + "/depth")) depth.push_back(e.path());
  std::sort(depth.begin(), depth.end());
  ASSERT_EQ(depth.size(), 10u);
  { std::ofstream(depth[6], std::ios::binary | std::ios::trunc) << "\x89PNG truncated"; }
  std::string text, err;
  EXPECT_EQ(cli({"run", seq, "--out", out, "--no-mesh"}, &text, &err), 4);
  EXPECT_NE(text.find("RUN INTERRUPTED: stopped after 6 of 10 frames"), std::string::npos) << text;
  EXPECT_NE(text.find(depth[6].filename().string()), std::string::npos) << text;
  auto stats = read_json(out + "/stats.json");
  EXPECT_EQ(stats["status"], "interrupted");
  EXPECT_EQ(io::read_tum_trajectory(out + "/trajectory.txt").size(), 6u);

  ASSERT_EQ(cli({"run", seq, "--out", out, "--no-mesh", "--skip-bad-frames"}, &text, &err), 0) << err;
  stats = read_json(out + "/stats.json");
  EXPECT_EQ(stats["status"], "ok");
  EXPECT_EQ(stats["skipped_frames"], 1);
  EXPECT_EQ(stats["frames"], 9);
  EXPECT_NE(err.find("skipping frame 6"), std::string::npos) << err;
}

// A budget below what the process needs (1 MiB): every closed sub-map but the warm ones goes to disk, the
// run goes on, and stats.json and a warning say that the budget could not be kept.
TEST(RunCommand, AMemoryBudgetThatCannotBeKeptIsReported) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq", out = tmp / "out";
  ASSERT_EQ(cli({"synth", seq, "--first", "30", "--width", "160", "--height", "120", "--noise", "off"}), 0);
  {
    std::ofstream(tmp / "c.yaml") << "pipeline:\n  submaps:\n    max_translation: 0.1\n  map_memory:\n"
                                  << "    budget_mb: 1\n    keep_recent: 0\n    spill_folder: "
                                  << tmp / "spill"
                                  << "\n";
  }
  std::string text, err;
  ASSERT_EQ(cli({"-c", tmp / "c.yaml", "run", seq, "--out", out, "--no-mesh", "--no-backend"}, &text, &err),
            0)
      << err;
  const auto stats = read_json(out + "/stats.json");
  ASSERT_GE(stats["submaps"].get<int>(), 3) << "sub-maps 10 cm apart";
  const auto& m = stats["map_memory"];
  EXPECT_GT(m["spills"].get<int>(), 0);
  EXPECT_GT(m["short_of_budget"].get<int>(), 0);
  EXPECT_EQ(m["spill_error"], "");
  EXPECT_NE(err.find("a budget that low cannot be kept"), std::string::npos) << err;
  EXPECT_TRUE(!std::filesystem::exists(tmp / "spill") || std::filesystem::is_empty(tmp / "spill"));
}

// A map that grows past --max-map-memory stops the run after the frame that took it there, with the outputs
// of the frames so far (exit 4); a first frame whose map alone would take half the limit is refused before
// any work (exit 2).
TEST(RunCommand, AMapPastTheMemoryLimitStopsTheRun) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq", out = tmp / "out";
  ASSERT_EQ(cli({"synth", seq, "--first", "30", "--width", "160", "--height", "120", "--noise", "off"}), 0);
  std::string text, err;
  ASSERT_EQ(cli({"run", seq, "--out", out, "--no-mesh", "--no-backend"}, &text, &err), 0) << err;
  const double full_gb = read_json(out + "/stats.json")["map_memory_mb"].get<double>() * 1024 * 1024 / 1e9;

  const std::string half = std::to_string(0.5 * full_gb);
  EXPECT_EQ(
      cli({"run", seq, "--out", out, "--no-mesh", "--no-backend", "--max-map-memory", half}, &text, &err), 4)
      << err;
  EXPECT_NE(err.find("GB allowed (--max-map-memory"), std::string::npos) << err;
  const auto stats = read_json(out + "/stats.json");
  EXPECT_EQ(stats["status"], "interrupted");
  const std::size_t kept = io::read_tum_trajectory(out + "/trajectory.txt").size();
  EXPECT_TRUE(kept > 0u && kept < 30u) << kept;
  EXPECT_NE(text.find("RUN INTERRUPTED: stopped after " + std::to_string(kept) + " of 30 frames"),
            std::string::npos)
      << text;

  EXPECT_EQ(cli({"run", seq, "--out", out, "--max-map-memory", "1e-6"}, &text, &err), 2);
  EXPECT_NE(err.find("integrating this frame alone would take about"), std::string::npos) << err;
  EXPECT_EQ(cli({"run", seq, "--out", out, "--max-map-memory", "0"}, &text, &err), 2);
  EXPECT_NE(err.find("must be a number > 0, got '0'"), std::string::npos) << err;
}

// --save-map writes a map that load_map reads back with every sub-map of the run and 'fdslam mesh'
// meshes; a second run replaces it; the --out folder itself or a folder of other files is refused before any
// work.
TEST(RunCommand, SaveMapWritesAMapThatLoads) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq", out = tmp / "out", saved = tmp / "map";
  ASSERT_EQ(cli({"synth", seq, "--first", "40", "--width", "160", "--height", "120", "--noise", "off"}), 0);
  { std::ofstream(tmp / "c.yaml") << "pipeline:\n  submaps:\n    max_translation: 0.2\n"; }
  std::string text, err;
  ASSERT_EQ(
      cli({"-c", tmp / "c.yaml", "run", seq, "--out", out, "--no-mesh", "--save-map", saved}, &text, &err), 0)
      << err;
  const auto stats = read_json(out + "/stats.json");
  ASSERT_TRUE(stats.contains("saved_map")) << stats.dump();
  EXPECT_GE(stats["submaps"].get<int>(), 2);
  EXPECT_EQ(stats["saved_map"]["submaps"], stats["submaps"]);
  EXPECT_GT(stats["saved_map"]["disk_mb"].get<double>(), 0.0);
  EXPECT_LT(stats["saved_map"]["disk_mb"].get<double>(), stats["saved_map"]["memory_mb"].get<double>());
  EXPECT_NE(err.find("map saved to " + saved), std::string::npos) << err;
  const pipeline::MapArchive map = pipeline::load_map(saved);
  EXPECT_EQ(map.submaps.size(), stats["submaps"].get<std::size_t>());
  // fdslam mesh fuses the saved map into a mesh; a folder that is not a saved map is named.
  ASSERT_EQ(cli({"mesh", saved, "--out", tmp / "meshes/saved.ply"}, &text, &err), 0) << err;
  EXPECT_NE(text.find("loaded " + std::to_string(map.submaps.size()) + " sub-maps"), std::string::npos)
      << text;
  const TriangleMesh mesh = io::read_ply(tmp / "meshes/saved.ply");
  EXPECT_GT(mesh.triangles.size(), 1000u);
  EXPECT_EQ(cli({"mesh", seq}, nullptr, &err), 2);
  EXPECT_NE(err.find(seq + ": no manifest.json"), std::string::npos) << err;

  ASSERT_EQ(cli({"run", seq, "--out", out, "--no-mesh", "--save-map", saved}, &text, &err), 0) << err;
  EXPECT_NE(err.find("replacing the earlier map in " + saved), std::string::npos) << err;
  EXPECT_EQ(cli({"run", seq, "--out", out, "--save-map", out}, nullptr, &err), 2);
  EXPECT_NE(err.find("is the --out folder"), std::string::npos) << err;
  EXPECT_EQ(cli({"run", seq, "--out", out, "--save-map", seq}, nullptr, &err), 2);
  EXPECT_NE(err.find("holds files that are not a saved map's"), std::string::npos) << err;
}

// --map starts the run inside a saved map: frames 20-59 of the sequence whose frames 0-29 made the map are
// relocalised into it and extend it (saved again into another folder); the map's own folder as --save-map,
// and a --map folder that is no saved map, are refused before any output is touched.
TEST(RunCommand, MapContinuesASavedMap) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq", out = tmp / "out", first = tmp / "map", extended = tmp / "extended";
  ASSERT_EQ(cli({"synth", seq, "--first", "60", "--width", "320", "--height", "240", "--noise", "off"}), 0);
  { std::ofstream(tmp / "c.yaml") << "pipeline:\n  submaps:\n    max_translation: 0.2\n"; }
  std::string text, err;
  ASSERT_EQ(cli({"-c", tmp / "c.yaml", "run", seq, "--frames", "0:30", "--out", tmp / "first", "--no-mesh",
                 "--save-map", first},
                &text, &err),
            0)
      << err;
  const std::size_t saved = pipeline::load_map(first).submaps.size();
  ASSERT_EQ(cli({"-c", tmp / "c.yaml", "run", seq, "--frames", "20:60", "--out", out, "--no-mesh", "--map",
                 first, "--save-map", extended},
                &text, &err),
            0)
      << err;
  EXPECT_NE(err.find("map loaded from " + first + ": " + std::to_string(saved) + " sub-maps"),
            std::string::npos)
      << err;
  const auto stats = read_json(out + "/stats.json");
  ASSERT_TRUE(stats.contains("loaded_map")) << stats.dump();
  EXPECT_EQ(stats["loaded_map"]["submaps"].get<std::size_t>(), saved);
  EXPECT_EQ(stats["loaded_submaps"].get<std::size_t>(), saved);
  EXPECT_TRUE(stats["loaded_map"]["relocalised"].get<bool>());
  ASSERT_GE(stats["relocalisations"].size(), 1u);
  EXPECT_EQ(stats["false_relocalisations"], 0) << "the map's data set is this one: checked";
  EXPECT_TRUE(stats["relocalisations"][0].contains("false"));
  EXPECT_GE(stats["tracked_fraction"].get<double>(), 0.9);
  EXPECT_LT(stats["ate_rmse"].get<double>(), 0.02);
  // submaps.txt marks the loaded ones (last column); the extended map holds them and the new ones.
  std::istringstream lines(read_text(out + "/submaps.txt"));
  std::string line;
  std::size_t loaded = 0, rows = 0;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    ++rows;
    loaded += line.back() == '1' ? 1 : 0;
  }
  EXPECT_EQ(loaded, saved);
  EXPECT_GT(rows, saved);
  EXPECT_EQ(pipeline::load_map(extended).submaps.size(), rows);

  // --localise-only tracks in the map without adding to it.
  ASSERT_EQ(cli({"-c", tmp / "c.yaml", "run", seq, "--frames", "20:40", "--out", tmp / "localised",
                 "--no-mesh", "--map", first, "--localise-only"},
                &text, &err),
            0)
      << err;
  const auto localised = read_json(tmp / "localised/stats.json");
  EXPECT_EQ(localised["submaps"].get<std::size_t>(), saved);
  EXPECT_TRUE(localised["loaded_map"]["relocalised"].get<bool>());
  EXPECT_GE(localised["tracked_fraction"].get<double>(), 0.9);
  EXPECT_FALSE(localised.contains("backend"));
  EXPECT_EQ(err.find("never relocalised"), std::string::npos) << err;
  EXPECT_EQ(cli({"run", seq, "--out", tmp / "again", "--localise-only"}, nullptr, &err), 2);
  EXPECT_NE(err.find("--localise-only needs --map"), std::string::npos) << err;
  EXPECT_EQ(
      cli({"run", seq, "--out", tmp / "again", "--map", first, "--localise-only", "--save-map", tmp / "m"},
          nullptr, &err),
      2);
  EXPECT_NE(err.find("no new map for --save-map"), std::string::npos) << err;

  EXPECT_EQ(cli({"run", seq, "--out", tmp / "again", "--map", first, "--save-map", first}, nullptr, &err), 2);
  EXPECT_NE(err.find("is the --map folder"), std::string::npos) << err;
  EXPECT_EQ(cli({"run", seq, "--out", out, "--map", seq}, nullptr, &err), 2);
  EXPECT_NE(err.find(seq + ": no manifest.json"), std::string::npos) << err;
  EXPECT_TRUE(std::filesystem::exists(out + "/stats.json")) << "a bad --map leaves the outputs alone";
}

TEST(RunCommand, NoBackendRunsTheDenseCoreOnly) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq", out = tmp / "out";
  ASSERT_EQ(cli({"synth", seq, "--first", "10", "--width", "320", "--height", "240", "--noise", "off"}), 0);
  std::string err;
  ASSERT_EQ(cli({"run", seq, "--out", out, "--no-mesh", "--no-backend"}, nullptr, &err), 0) << err;
  const auto stats = read_json(out + "/stats.json");
  EXPECT_EQ(stats["frames"], 10);
  EXPECT_FALSE(stats.contains("backend"));
}

TEST(RunCommand, OutputIntoTheDatasetFolderIsRefused) {
  fdslam::testing::TempDir tmp;
  const std::string seq = tmp / "seq";
  ASSERT_EQ(cli({"synth", seq, "--first", "3", "--width", "160", "--height", "120", "--noise", "off"}), 0);
  const std::string gt = read_text(seq + "/groundtruth.txt");
  std::string err;
  EXPECT_EQ(cli({"run", seq, "--out", seq + "/.", "--no-mesh"}, nullptr, &err), 2);
  EXPECT_NE(err.find("is the data-set folder"), std::string::npos) << err;
  EXPECT_EQ(read_text(seq + "/groundtruth.txt"), gt);
  EXPECT_FALSE(std::filesystem::exists(seq + "/stats.json"));
}

TEST(RunCommand, BadDatasetIsAnErrorNamingIt) {
  fdslam::testing::TempDir tmp;
  std::string err;
  EXPECT_EQ(cli({"run", tmp / "nothing", "--out", tmp / "o"}, nullptr, &err), 2);
  EXPECT_NE(err.find("nothing"), std::string::npos) << err;
}

// `fdslam run` on the first `frames` frames of `dir` into tmp/out (no mesh); its stats.json, or null after
// reporting a failed run. `text`: what the run printed.
nlohmann::json run_first_frames(const std::filesystem::path& dir, int frames,
                                const fdslam::testing::TempDir& tmp, std::string& text) {
  std::string err;
  const int rc =
      cli({"run", dir.string(), "--out", tmp / "out", "--max-frames", std::to_string(frames), "--no-mesh"},
          &text, &err);
  EXPECT_EQ(rc, 0) << err;
  return rc == 0 ? read_json(tmp / "out/stats.json") : nlohmann::json();
}

// CI-sized run on real data: the first 200 RedKitchen frames. The full 1000-frame run (make bench) beats this
// bound; it guards against regressions of the tracker and the sub-map logic.
TEST(RunCommand, RedKitchenFirst200Frames) {
  FDSLAM_REQUIRE_DATA(dir, "7scenes_redkitchen");
  fdslam::testing::TempDir tmp;
  std::string text;
  const auto stats = run_first_frames(dir, 200, tmp, text);
  if (stats.is_null()) return;
  EXPECT_EQ(stats["frames"], 200);
  EXPECT_EQ(stats["lost_frames"], 0);
  EXPECT_LT(stats["ate_rmse"].get<double>(), 0.025) << text;
  ASSERT_TRUE(stats.contains("drift_per_metre")) << "the first 200 frames travel more than 1 m";
  EXPECT_GT(stats["drift_per_metre"]["pairs"].get<int>(), 10);
  // Measured 0.108 m/m and 2.9 deg/m: the camera-frame error over 1 m of path includes the rotation error's
  // lever arm, and the reference is KinectFusion's, not motion capture (the synthetic loop reads 0.0025 m/m).
  EXPECT_LT(stats["drift_per_metre"]["rmse"].get<double>(), 0.15) << text;
  EXPECT_NE(text.find("drift per metre"), std::string::npos) << text;
  // 7-Scenes colour is not registered to depth: the run drops the photometric term and says so in the
  // resolved config it writes.
  EXPECT_EQ(load_config(tmp / "out/config.yaml").pipeline.tracker.photometric_weight, 0.0);
}

// The back-end end to end on real data: RedKitchen's first 600 frames make three sub-maps (frames 0, 384
// and 579 start them); sub-map 2 returns near sub-map 0, and the dense alignment links them. Measured: ATE
// 0.0333 m with the back-end, 0.0326 m without (the full 1000 frames: 0.0345 against 0.0363, make bench).
TEST(RunCommand, RedKitchenBackEnd600Frames) {
  FDSLAM_REQUIRE_DATA(dir, "7scenes_redkitchen");
  fdslam::testing::TempDir tmp;
  std::string text;
  const auto stats = run_first_frames(dir, 600, tmp, text);
  if (stats.is_null()) return;
  EXPECT_EQ(stats["lost_frames"], 0);
  EXPECT_EQ(stats["submaps"], 3);
  const auto& backend = stats["backend"];
  EXPECT_EQ(backend["keyframes"], 3);
  EXPECT_GE(backend["total_loop_constraints"].get<int>(), 1) << "sub-map 2 revisits sub-map 0";
  EXPECT_TRUE(backend["errors"].empty()) << backend["errors"].dump();
  EXPECT_LT(stats["ate_rmse"].get<double>(), 0.04) << text;
}

// Issue 19's loop on real data: RedKitchen frames 0:500 saved, frames 500:1000 run in the saved map. The
// second run relocalises into the first one's frame, so the two trajectories together fit the ground truth
// with one alignment (ATE <= 0.05 m), no relocalisation or loop is false, and the extended map's mesh is
// close to the reference fused at the ground-truth poses (scripts/map_sessions.sh compares it with a
// single run's: docs/records/map_storage.md).
TEST(RunCommand, RedKitchenSecondSessionInTheSavedMap) {
  FDSLAM_REQUIRE_DATA(dir, "7scenes_redkitchen");
  fdslam::testing::TempDir tmp;
  std::string text, err;
  ASSERT_EQ(cli({"run", dir.string(), "--frames", "0:500", "--out", tmp / "a", "--no-mesh", "--save-map",
                 tmp / "map"},
                &text, &err),
            0)
      << err;
  ASSERT_EQ(cli({"run", dir.string(), "--frames", "500:1000", "--out", tmp / "b", "--map", tmp / "map"},
                &text, &err),
            0)
      << err;
  const auto stats = read_json(tmp / "b/stats.json");
  EXPECT_TRUE(stats["loaded_map"]["relocalised"].get<bool>()) << text;
  EXPECT_EQ(stats["false_relocalisations"], 0);
  EXPECT_EQ(stats["false_loops"], 0);
  EXPECT_GE(stats["tracked_fraction"].get<double>(), 0.95);
  {
    std::ofstream joint(tmp / "joint.txt"), gt(tmp / "joint_gt.txt");
    joint << read_text(tmp / "a/trajectory.txt") << read_text(tmp / "b/trajectory.txt");
    gt << read_text(tmp / "a/groundtruth.txt") << read_text(tmp / "b/groundtruth.txt");
  }
  ASSERT_EQ(cli({"eval", "ate", tmp / "joint_gt.txt", tmp / "joint.txt", "--save-json", tmp / "ate.json"},
                &text, &err),
            0)
      << err;
  const auto ate = read_json(tmp / "ate.json");
  std::cout << "two sessions, one alignment: ATE " << ate["rmse"] << " m over " << ate["pairs"] << " poses\n";
  EXPECT_GE(ate["pairs"].get<int>(), 975) << "both sessions' frames";
  EXPECT_LE(ate["rmse"].get<double>(), 0.05);
  ASSERT_EQ(cli({"fuse", dir.string(), "--origin", "world", "--out", tmp / "reference.ply"}, &text, &err), 0)
      << err;
  ASSERT_EQ(cli({"eval", "recon", tmp / "b/mesh.ply", tmp / "reference.ply", "--align", tmp / "joint_gt.txt",
                 tmp / "joint.txt", "--save-json", tmp / "recon.json"},
                &text, &err),
            0)
      << err;
  const auto recon = read_json(tmp / "recon.json");
  std::cout << "extended map against the ground-truth fusion: " << recon.dump() << "\n";
  EXPECT_LT(recon["mean"].get<double>(), 0.03);
  EXPECT_GT(recon["completeness"].get<double>(), 0.5);
}

}  // namespace
}  // namespace fdslam::app
