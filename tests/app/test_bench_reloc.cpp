#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_test_util.hpp"
#include "test_data.hpp"

namespace fdslam::app {
namespace {

using testing::cli;

// The synthetic loop at 320x240, 40 frames of the 600-frame loop's first part (0.2 m / 0.2 rad apart every
// few frames): pairs that share view, each method scored, the JSON in the documented names.
TEST(BenchReloc, ScoresOrbAndFpfhOnASyntheticSequence) {
  fdslam::testing::TempDir tmp;
  const std::string dir = tmp / "seq";
  std::string out, err;
  ASSERT_EQ(cli({"synth", dir, "--frames", "200", "--first", "60", "--width", "320", "--height", "240"}, &out,
                &err),
            0)
      << err;
  const std::string json = tmp / "reloc.json";
  ASSERT_EQ(
      cli({"bench", "reloc", dir, "--methods", "orb,fpfh", "--pairs", "20", "--json", json}, &out, &err), 0)
      << err;
  EXPECT_NE(out.find("orb"), std::string::npos) << out;
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  ASSERT_GE(j["pairs"].get<int>(), 5) << j.dump(2);
  EXPECT_LE(j["pairs"].get<int>(), 20);
  // Measured at 20 pairs: orb 100 %, fpfh 55 % (the room's large planes give FPFH few distinct points).
  for (const auto& [m, min_rate] : {std::pair{"orb", 0.8}, std::pair{"fpfh", 0.3}}) {
    const auto& s = j["methods"][m];
    ASSERT_TRUE(s.is_object()) << m;
    for (const char* key : {"success_rate", "trans_rmse", "rot_rmse_deg", "ms_per_pair"})
      EXPECT_TRUE(s[key].is_number()) << m << "." << key;
    EXPECT_GT(s["success_rate"].get<double>(), min_rate) << m << ": " << s.dump();
    EXPECT_GT(s["ms_per_pair"].get<double>(), 0.0);
  }
}

TEST(BenchReloc, RejectsUnknownMethodsAndDataWithoutPoses) {
  fdslam::testing::TempDir tmp;
  const std::string dir = tmp / "seq";
  std::string out, err;
  ASSERT_EQ(cli({"synth", dir, "--frames", "10", "--width", "160", "--height", "120"}, &out, &err), 0) << err;
  EXPECT_EQ(cli({"bench", "reloc", dir, "--methods", "sift"}, &out, &err), 2);
  EXPECT_NE(err.find("unknown method 'sift'"), std::string::npos) << err;
  EXPECT_EQ(cli({"bench", "reloc", dir, "--methods", "learned", "--model", tmp / "none.pt"}, &out, &err), 2);
  EXPECT_NE(err.find("none.pt: model file not found"), std::string::npos) << err;
  std::filesystem::remove(std::filesystem::path(dir) / "groundtruth.txt");
  EXPECT_EQ(cli({"bench", "reloc", dir}, &out, &err), 2);
  EXPECT_NE(err.find("ground-truth"), std::string::npos) << err;
}

}  // namespace
}  // namespace fdslam::app
