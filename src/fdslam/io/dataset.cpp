#include "fdslam/io/dataset.hpp"

#include <filesystem>

#include "fdslam/core/error.hpp"
#include "fdslam/core/name_table.hpp"
#include "fdslam/io/indexed_dataset.hpp"
#include "fdslam/io/scannet_dataset.hpp"
#include "fdslam/io/seven_scenes_dataset.hpp"
#include "fdslam/io/tum_dataset.hpp"

namespace fdslam::io {
namespace fs = std::filesystem;
namespace {

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool looks_like_tum(const std::string& folder) {
  return is_file(fs::path(folder) / "rgb.txt") || is_file(fs::path(folder) / "depth.txt") ||
         !find_associations_file(folder).empty();
}

}  // namespace

namespace {
constexpr NameTable<Layout, 5> kLayoutNames{{{Layout::Auto, "auto"},
                                             {Layout::Tum, "tum"},
                                             {Layout::IclNuim, "icl"},
                                             {Layout::SevenScenes, "7scenes"},
                                             {Layout::ScanNet, "scannet"}}};
}  // namespace

std::string to_string(Layout layout) {
  return name_of(kLayoutNames, layout);
}

Layout parse_layout(const std::string& name) {
  return value_of(kLayoutNames, name, "data-set layout");
}

Layout detect_layout(const std::string& folder) {
  // Most specific first: a 7-Scenes folder may also hold derived TUM-style files (associations_tum.txt).
  if (looks_like_seven_scenes(folder)) return Layout::SevenScenes;
  if (looks_like_scannet(folder)) return Layout::ScanNet;
  if (!find_freiburg_ground_truth(folder).empty()) return Layout::IclNuim;
  if (looks_like_tum(folder)) return Layout::Tum;
  return Layout::Auto;
}

std::unique_ptr<Dataset> open_dataset(const std::string& folder, const DatasetConfig& config) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(folder + ": data-set folder not found");
  validate_config(config);
  const Layout layout = config.layout == Layout::Auto ? detect_layout(folder) : config.layout;
  switch (layout) {
    case Layout::Tum:
    case Layout::IclNuim:
      return open_tum_dataset(folder, config, layout);
    case Layout::SevenScenes: {
      std::vector<std::string> warnings;
      // TUM's own lists (not the *_tum.txt copies of the 7-Scenes data that some releases ship).
      if (config.layout == Layout::Auto &&
          (is_file(fs::path(folder) / "rgb.txt") || is_file(fs::path(folder) / "depth.txt")))
        warnings.push_back(folder +
                           ": read as 7-Scenes (frame-*.color files); its TUM lists (rgb.txt, depth.txt) and "
                           "any groundtruth.txt are ignored (--layout tum reads them)");
      return open_seven_scenes_dataset(folder, config, std::move(warnings));
    }
    case Layout::ScanNet:
      return open_scannet_dataset(folder, config);
    case Layout::Auto:
      break;
  }
  throw InputError(
      folder +
      ": no known RGB-D data-set layout; looked for 7-Scenes (frame-XXXXXX.color.png/jpg), ScanNet "
      "(color/ and depth/ folders), ICL-NUIM (*.gt.freiburg) and TUM RGB-D (rgb.txt, depth.txt or "
      "an associations file 'ts path ts path')");
}

}  // namespace fdslam::io
