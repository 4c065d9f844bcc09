#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_test_util.hpp"
#include "test_data.hpp"

namespace fdslam::app {
namespace {

using testing::cli;

TEST(DatasetCommand, WritesFragmentsOfEverySequence) {
  fdslam::testing::TempDir tmp;
  std::string out, err;
  for (const char* scene : {"default", "random"})
    ASSERT_EQ(cli({"synth", tmp / scene, "--scene", scene, "--frames", "200", "--first", "20", "--width",
                   "160", "--height", "120"},
                  &out, &err),
              0)
        << err;
  ASSERT_EQ(
      cli({"dataset", tmp / "data", tmp / "default", tmp / "random", "--fragment", "10", "--points", "500"},
          &out, &err),
      0)
      << err;
  EXPECT_NE(out.find("wrote 4 fragments of 2 sequence(s)"), std::string::npos) << out;
  std::ifstream in(tmp / "data/index.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["fragments"].size(), 4u);
  EXPECT_EQ(j["fragments"][0]["sequence"], "default");
  EXPECT_EQ(j["fragments"][3]["sequence"], "random");
  EXPECT_LE(j["fragments"][2]["points"].get<int>(), 500);
  EXPECT_EQ(j["overlaps"].size(), 2u) << "one pair per sequence, none across";
  EXPECT_TRUE(std::filesystem::exists(tmp / "data/clouds/random_1.ply"));

  EXPECT_EQ(cli({"dataset", tmp / "d2", tmp / "default", tmp / "default/"}, &out, &err), 2);
  EXPECT_NE(err.find("also named 'default'"), std::string::npos) << err;
}

}  // namespace
}  // namespace fdslam::app
