#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.hpp"
#include "fdslam/app/command.hpp"
#include "fdslam/app/config.hpp"
#include "fdslam/core/error.hpp"
#include "input_error.hpp"
#include "test_data.hpp"

namespace fdslam::app {
namespace {

using testing::CliResult;
const auto cli = testing::run_fdslam;

void write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

TEST(Cli, HelpListsTheCommands) {
  const auto r = cli({"--help"});
  EXPECT_EQ(r.code, 0);
  for (const char* command : {"info", "synth", "eval", "run", "config"})
    EXPECT_NE(r.out.find(command), std::string::npos);
  const auto ate = cli({"eval", "ate", "--help"});
  EXPECT_EQ(ate.code, 0);
  EXPECT_NE(ate.out.find("GROUNDTRUTH"), std::string::npos);
}

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(cli({}).code, 2);
  EXPECT_EQ(cli({"nonsense"}).code, 2);
  EXPECT_EQ(cli({"eval", "ate", "only_one_file.txt"}).code, 2);
  EXPECT_EQ(cli({"eval", "rpe", "a", "b", "--delta-unit", "lightyears"}).code, 2);
}

// Issue 18's CLI conventions: an unknown command is named, ranges read as people write them, --version,
// global options after the command, and `run --help` lists the outputs and exit codes.
TEST(Cli, ConventionsPeopleExpect) {
  auto r = cli({"nonsense"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown command 'nonsense'; the commands are: info, synth"), std::string::npos)
      << r.err;
  r = cli({"run", "x", "--stride", "0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--stride: must be a number > 0, got '0'"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 200u) << r.err;
  r = cli({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("fdslam ", 0), 0u) << r.out;
  r = cli({"config", "--print", "-j", "1", "-v"});  // global options after the command
  EXPECT_EQ(r.code, 0) << r.err;
  r = cli({"run", "--help"});
  EXPECT_EQ(r.code, 0);
  for (const char* text : {"trajectory.txt", "stats.json", "Exit codes", "3 the run failed", "Examples"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
}

TEST(Cli, MissingAndMalformedTrajectoriesNameTheFile) {
  fdslam::testing::TempDir tmp;
  const auto missing = cli({"eval", "ate", tmp / "nope.txt", tmp / "nope2.txt"});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nope.txt: file not found"), std::string::npos) << missing.err;

  write(tmp / "gt.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 1\n");
  write(tmp / "nan.txt", "1.0 0 0 0 0 0 0 1\n2.0 nan 0 0 0 0 0 1\n");
  const auto nan = cli({"eval", "ate", tmp / "gt.txt", tmp / "nan.txt"});
  EXPECT_EQ(nan.code, 2);
  EXPECT_NE(nan.err.find("nan.txt:2"), std::string::npos) << nan.err;

  write(tmp / "back.txt", "2.0 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n");
  const auto back = cli({"eval", "rpe", tmp / "gt.txt", tmp / "back.txt"});
  EXPECT_EQ(back.code, 2);
  EXPECT_NE(back.err.find("back.txt:2"), std::string::npos) << back.err;

  write(tmp / "empty.txt", "# nothing here\n");
  const auto empty = cli({"eval", "ate", tmp / "gt.txt", tmp / "empty.txt"});
  EXPECT_EQ(empty.code, 2);
  EXPECT_NE(empty.err.find("empty.txt: no pose found"), std::string::npos) << empty.err;
}

TEST(Cli, EvalAteAndRpeOnFr1Xyz) {
  FDSLAM_REQUIRE_DATA(dir, "tum_fr1_xyz_trajectories");
  const std::string gt = (dir / "groundtruth.txt").string(), est = (dir / "rgbdslam_estimate.txt").string();
  const auto text = cli({"eval", "ate", gt, est});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("rmse    0.013473 m"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("786 pose pairs"), std::string::npos) << text.out;

  const auto json = cli({"eval", "rpe", gt, est, "--delta", "1", "--delta-unit", "s", "--json"});
  ASSERT_EQ(json.code, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["pairs"], 753);
  EXPECT_NEAR(j["rmse"].get<double>(), 0.021217, 1e-6);
  EXPECT_NEAR(j["rotation_rmse_deg"].get<double>(), 0.934480, 1e-6);
}

TEST(Cli, ConfigPrintRoundTripsAndFileOverridesDefaults) {
  fdslam::testing::TempDir tmp;
  const auto defaults = cli({"config", "--print"});
  ASSERT_EQ(defaults.code, 0);
  EXPECT_EQ(to_yaml(parse_config(defaults.out, "printed")), defaults.out);

  write(tmp / "c.yaml",
        "eval:\n  rpe:\n    delta: 5\n    delta_unit: f\ndataset:\n  intrinsics: [500, 501, 320, 240]\n");
  const auto custom = cli({"-c", tmp / "c.yaml", "config", "--print"});
  ASSERT_EQ(custom.code, 0) << custom.err;
  const AppConfig c = parse_config(custom.out, "printed");
  EXPECT_EQ(c.rpe.delta, 5.0);
  EXPECT_EQ(c.rpe.unit, eval::DeltaUnit::Frames);
  ASSERT_TRUE(c.dataset.intrinsics.has_value());
  EXPECT_EQ(c.dataset.intrinsics->fy, 501.0);
}

// Fields that were once only in the code reach the structs they set, and bad values there are refused with
// the field's name.
TEST(Cli, BackEndAndModelRefreshFieldsAreRead) {
  const AppConfig c = parse_config(
      "pipeline:\n  model_refresh:\n    max_frames: 5\n  backend:\n    orb:\n      levels: 6\n"
      "    association:\n      fine_max_hamming: 80\n    culling:\n      min_visible: 3\n"
      "    ba:\n      chi2_outlier_rgbd: 9.5\n",
      "test");
  EXPECT_EQ(c.pipeline.model_refresh.max_frames, 5);
  EXPECT_EQ(c.pipeline.backend.orb.levels, 6);
  EXPECT_EQ(c.pipeline.backend.map.association.fine.max_hamming, 80);
  EXPECT_EQ(c.pipeline.backend.map.culling.min_visible, 3);
  EXPECT_EQ(c.pipeline.backend.ba.chi2_outlier_rgbd, 9.5);
  EXPECT_INPUT_ERROR(parse_config("pipeline:\n  backend:\n    orb:\n      scale_factor: 0.9\n", "test"),
                     "test: 'pipeline.backend.orb.scale_factor' must be > 1 (got 0.9)");
  AppConfig bad;
  bad.pipeline.backend.orb.scale_factor = 0.9f;
  EXPECT_INPUT_ERROR(bad.pipeline.validate(), "backend.orb: scale_factor must be > 1");
}

TEST(Cli, ConfigTyposAndWrongTypesAreErrors) {
  fdslam::testing::TempDir tmp;
  write(tmp / "typo.yaml", "eval:\n  rpe:\n    delat: 5\n");
  const auto typo = cli({"-c", tmp / "typo.yaml", "config", "--print"});
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.err.find("'eval.rpe.delat' is an unknown key"), std::string::npos) << typo.err;

  write(tmp / "type.yaml", "synth:\n  frames: many\n");
  const auto type = cli({"-c", tmp / "type.yaml", "config", "--print"});
  EXPECT_EQ(type.code, 2);
  EXPECT_NE(type.err.find("'synth.frames' has the wrong type"), std::string::npos) << type.err;

  write(tmp / "bad.yaml", "eval: [unclosed\n");
  EXPECT_EQ(cli({"-c", tmp / "bad.yaml", "config"}).code, 2);
}

/// The key paths ("pipeline.tsdf.voxel_size") of a YAML tree's maps.
void key_paths(const YAML::Node& node, const std::string& prefix, std::vector<std::string>& out) {
  if (!node.IsMap()) return out.push_back(prefix);
  for (const auto& kv : node)
    key_paths(kv.second, prefix + (prefix.empty() ? "" : ".") + kv.first.as<std::string>(), out);
}

// The file holds every field of the configuration (a missing one would be read as its default, so the
// values alone could not tell) with the default values.
TEST(Cli, DefaultConfigFileMatchesTheDefaults) {
  const auto path = std::filesystem::path(FDSLAM_SOURCE_DIR) / "configs" / "default.yaml";
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  EXPECT_EQ(to_yaml(load_config(path.string())), to_yaml(AppConfig{}))
      << "configs/default.yaml is out of date: regenerate it with 'fdslam config --print'";
  std::vector<std::string> in_file, in_defaults;
  key_paths(YAML::LoadFile(path.string()), "", in_file);
  key_paths(YAML::Load(to_yaml(AppConfig{})), "", in_defaults);
  EXPECT_EQ(in_file, in_defaults)
      << "configs/default.yaml lacks or adds fields: compare it with 'fdslam config --print'";
}

// The switches that were measured and left off live in one section that --print marks, and nowhere else;
// a config file of an earlier version that sets one where it was is told where it went.
TEST(Cli, ExperimentalSwitchesLiveInTheirMarkedSectionAndMovedKeysAreNamed) {
  const auto printed = cli({"config", "--print"});
  ASSERT_EQ(printed.code, 0);
  const auto section = printed.out.find("  experimental:\n");
  ASSERT_NE(section, std::string::npos);
  EXPECT_EQ(printed.out.find("# EXPERIMENTAL", section), printed.out.find('\n', section) + 1)
      << "the comment opens the section";
  std::vector<std::string> keys;
  key_paths(YAML::Load(printed.out), "", keys);
  for (const char* name :
       {"photometric_affine", "robust_term_scales", "depth_weight_power", "use_features", "wide_search"})
    for (const std::string& k : keys) {
      if (k.find(name) != std::string::npos) {
        EXPECT_EQ(k.rfind("pipeline.experimental.", 0), 0u) << k << " outside pipeline.experimental";
      }
    }
  fdslam::testing::TempDir tmp;
  write(tmp / "old.yaml", "pipeline:\n  loops:\n    min_inlier_fraction: 0.4\n");
  const auto old = cli({"-c", tmp / "old.yaml", "config", "--print"});
  EXPECT_EQ(old.code, 2);
  EXPECT_NE(
      old.err.find(
          "'pipeline.loops.min_inlier_fraction' has moved to 'pipeline.verification.min_inlier_fraction'"),
      std::string::npos)
      << old.err;
}

// Every config file the repository ships (configs/, the cross-validation variants among them) still reads.
TEST(Cli, EveryShippedConfigFileLoads) {
  int n = 0;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(std::filesystem::path(FDSLAM_SOURCE_DIR) / "configs")) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    EXPECT_NO_THROW(load_config(e.path().string())) << e.path();
  }
  EXPECT_GE(n, 3);
}

TEST(Cli, IntrinsicsParsing) {
  const auto k = parse_intrinsics("517.3,516.5,318.6,255.3");
  EXPECT_DOUBLE_EQ(k.fx, 517.3);
  EXPECT_DOUBLE_EQ(k.cy, 255.3);
  EXPECT_THROW(parse_intrinsics("1,2,3"), InputError);
  EXPECT_THROW(parse_intrinsics("a,b,c,d"), InputError);
}

}  // namespace
}  // namespace fdslam::app
