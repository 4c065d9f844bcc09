#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "cli_test_util.hpp"
#include "test_data.hpp"

namespace fdslam::app {
namespace {

using testing::cli;

// A tiny network trained for one short epoch per stage on a synthetic sequence's fragments, then used by
// the relocalisation benchmark: the commands fit together (what the model is worth is docs/records/place's).
TEST(TrainCommand, TrainsATinyModelThatBenchRelocUses) {
  fdslam::testing::TempDir tmp;
  std::string out, err;
  // Three sequences: a query's negatives and its other negative come from the two it is not in.
  for (const auto& [name, scene, seed] : {std::tuple{"default", "default", "1"},
                                          std::tuple{"r1", "random", "1"}, std::tuple{"r2", "random", "2"}})
    ASSERT_EQ(cli({"synth", tmp / name, "--scene", scene, "--seed", seed, "--frames", "200", "--first", "40",
                   "--width", "160", "--height", "120"},
                  &out, &err),
              0)
        << err;
  ASSERT_EQ(cli({"dataset", tmp / "data", tmp / "default", tmp / "r1", tmp / "r2", "--fragment", "5",
                 "--points", "600"},
                &out, &err),
            0)
      << err;
  std::ofstream(tmp / "tiny.yaml")
      << "train:\n"
         "  net: {k_local: 8, local_dim: 32, keypoints: 32, k_global: 8,\n"
         "        global_hidden: 32, vlad_dim: 16, clusters: 8, global_dim: 32}\n"
         "  local: {steps_per_epoch: 2, pairs_per_batch: 2, anchors: 32}\n"
         "  global: {steps_per_epoch: 2, positives: 1, negatives: 2}\n";
  const std::string model = tmp / "m.pt";
  ASSERT_EQ(cli({"-c", tmp / "tiny.yaml", "train", "--data", tmp / "data", "--out", model, "--local-epochs",
                 "1", "--global-epochs", "1"},
                &out, &err),
            0)
      << err;
  EXPECT_NE(out.find("wrote " + model), std::string::npos) << out;
  ASSERT_TRUE(std::filesystem::exists(model));
  std::ifstream curve(model + ".loss.csv");
  std::string line;
  std::size_t rows = 0;
  while (std::getline(curve, line)) ++rows;
  EXPECT_EQ(rows, 1u + 2u + 2u) << "header, 2 steps per stage";
  EXPECT_TRUE(std::filesystem::exists(model + ".checkpoints/model.pt"));

  const std::string json = tmp / "reloc.json";
  ASSERT_EQ(cli({"bench", "reloc", tmp / "default", "--methods", "learned,combined,orb", "--model", model,
                 "--pairs", "4", "--json", json},
                &out, &err),
            0)
      << err;
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  for (const char* m : {"learned", "combined", "orb"}) {
    ASSERT_TRUE(j["methods"][m].is_object()) << m;
    EXPECT_GT(j["methods"][m]["ms_per_pair"].get<double>(), 0.0) << m;
  }

  // The retrieval benchmark on the same fragments: recall in [0, 1] over the queries that have a neighbour.
  const std::string rjson = tmp / "retrieval.json";
  ASSERT_EQ(cli({"bench", "retrieval", tmp / "data", "--model", model, "--json", rjson}, &out, &err), 0)
      << err;
  std::ifstream rin(rjson);
  const auto r = nlohmann::json::parse(rin);
  EXPECT_EQ(r["fragments"].get<int>(), 24);
  EXPECT_GT(r["queries"].get<int>(), 10);
  EXPECT_LE(r["recall_at_1"].get<double>(), r["recall_at_5"].get<double>());
  EXPECT_GT(r["query_ms_1000"].get<double>(), 0.0);

  EXPECT_EQ(cli({"train", "--data", tmp / "nothing", "--out", tmp / "x.pt"}, &out, &err), 2);
  EXPECT_NE(err.find("nothing/index.json"), std::string::npos) << err;
}

}  // namespace
}  // namespace fdslam::app
