// The configuration file against the bounds each field declares beside its struct (the *_fields.hpp
// headers): what a file cannot set, the library refuses too, with the same words.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "fdslam/app/config.hpp"
#include "input_error.hpp"
#include "test_data.hpp"

namespace fdslam::app {
namespace {

AppConfig read(const std::string& yaml) {
  return parse_config(yaml, "bad.yaml");
}

// The message names the file, the full key, what the bound asks and the value read.
TEST(Config, AnOutOfBoundsValueNamesTheFileAndTheKey) {
  EXPECT_INPUT_ERROR(read("pipeline:\n  tsdf:\n    voxel_size: -1\n"),
                     "bad.yaml: 'pipeline.tsdf.voxel_size' must be positive (got -1)");
  EXPECT_INPUT_ERROR(
      read("pipeline:\n  tsdf:\n    truncation: 0.01\n"),
      "bad.yaml: 'pipeline.tsdf.truncation' must be >= 2 * voxel_size (got 0.01 with voxel_size 0.01)");
  EXPECT_INPUT_ERROR(read("pipeline:\n  tracker:\n    iterations: [10, 0, 4]\n"),
                     "bad.yaml: 'pipeline.tracker.iterations[1]' must be at least 1 (got 0)");
  EXPECT_INPUT_ERROR(read("pipeline:\n  experimental:\n    residual_scale:\n      huber_k: 0\n"),
                     "bad.yaml: 'pipeline.experimental.residual_scale.huber_k' must be positive (got 0)");
  EXPECT_INPUT_ERROR(read("pipeline:\n  backend:\n    association:\n      coarse_max_ratio: 1.5\n"),
                     "bad.yaml: 'pipeline.backend.association.coarse_max_ratio' must be in (0, 1] (got 1.5)");
  EXPECT_INPUT_ERROR(read("eval:\n  reloc:\n    covisibility:\n      alpha: .nan\n"),
                     "bad.yaml: 'eval.reloc.covisibility.alpha' must be in (0, 1] (got nan)");
  // Also in a section this run may not use: a bad value is an error where it is written.
  EXPECT_INPUT_ERROR(read("train:\n  local:\n    pairs_per_batch: 0\n"),
                     "bad.yaml: 'train.local.pairs_per_batch' must be at least 1 (got 0)");

  fdslam::testing::TempDir tmp;
  const std::string path = (tmp.path() / "c.yaml").string();
  std::ofstream(path) << "synth:\n  frames: 0\n";
  EXPECT_INPUT_ERROR(load_config(path), path + ": 'synth.frames' must be at least 1 (got 0)");
}

TEST(Config, ValuesOnTheirBoundsAreRead) {
  const AppConfig c = read(
      "pipeline:\n  tsdf:\n    max_weight: 255\n  verification:\n    min_inlier_fraction: 1\n"
      "    min_agreement: 0\n  submaps:\n    handover_frames: 0\n  tracker:\n    levels: 4\n"
      "    iterations: [1, 1, 1, 1]\n    max_normal_angle_deg: 180\n");
  EXPECT_EQ(c.pipeline.tsdf.max_weight, 255.0);
  EXPECT_EQ(c.pipeline.verification.min_inlier_fraction, 1.0);
  EXPECT_EQ(c.pipeline.tracker.levels, 4);
  EXPECT_NO_THROW(c.pipeline.validate());
}

// A value is refused when read and when the library is handed it, in the same words: one list declares both.
TEST(Config, ReadingAndTheLibraryRefuseTheSameValues) {
  struct Case {
    std::string yaml;
    std::function<void(AppConfig&)> set;
    std::string problem;
  };
  const Case cases[] = {
      {"pipeline:\n  submaps:\n    handover_min_coverage: 1.5\n",
       [](AppConfig& c) { c.pipeline.submaps.handover_min_coverage = 1.5; },
       "handover_min_coverage' must be in [0, 1] (got 1.5)"},
      {"pipeline:\n  relocalisation:\n    min_inliers: 2\n",
       [](AppConfig& c) { c.pipeline.relocalisation.min_inliers = 2; },
       "min_inliers' must be at least 3 (got 2)"},
      {"pipeline:\n  experimental:\n    wide_search:\n      rotation_step_deg: 90\n",
       [](AppConfig& c) { c.pipeline.wide_search.rotation_step_deg = 90.0; },
       "rotation_step_deg' must be in (0, 90) (got 90)"},
      {"pipeline:\n  backend:\n    ba:\n      num_threads: 0\n",
       [](AppConfig& c) { c.pipeline.backend.ba.num_threads = 0; },
       "num_threads' must be at least 1 (got 0)"},
  };
  for (const Case& k : cases) {
    EXPECT_INPUT_ERROR(read(k.yaml), k.problem);
    AppConfig c;
    k.set(c);
    std::string library = k.problem;
    library.erase(library.find('\''), 1);  // the library names the key without quotes
    EXPECT_INPUT_ERROR(c.pipeline.validate(), library);
  }
}

// The defaults, and configs/default.yaml, pass every section's validation.
TEST(Config, TheDefaultConfigPassesValidation) {
  const auto path = std::filesystem::path(FDSLAM_SOURCE_DIR) / "configs" / "default.yaml";
  for (AppConfig c : {AppConfig{}, load_config(path.string())}) {
    EXPECT_NO_THROW(c.pipeline.validate());
    EXPECT_NO_THROW(c.train.validate("train"));
    EXPECT_NO_THROW(c.fragments.validate("fragments"));
    EXPECT_NO_THROW(c.reloc.validate("eval.reloc"));
    EXPECT_NO_THROW(c.place.ransac.validate("place.ransac"));
    EXPECT_NO_THROW(c.place.orb.validate("place.orb"));
    for (const sim::SceneKind scene :
         {sim::SceneKind::Default, sim::SceneKind::Random, sim::SceneKind::Building}) {
      c.synth.scene = scene;  // each scene's own section is checked
      EXPECT_NO_THROW(c.synth.validate()) << sim::to_string(scene);
    }
  }
}

}  // namespace
}  // namespace fdslam::app
