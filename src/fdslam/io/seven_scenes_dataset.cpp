#include "fdslam/io/seven_scenes_dataset.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <map>
#include <optional>

#include "fdslam/core/error.hpp"
#include "fdslam/io/indexed_dataset.hpp"
#include "fdslam/io/matrix_text.hpp"
#include "fdslam/io/text_parse.hpp"

namespace fdslam::io {
namespace fs = std::filesystem;
namespace {

constexpr double kFrameRate = 30.0;  // 7-Scenes has no timestamps: index / 30 s

/// A colour file found in the folder: its frame number and the digits as written.
struct ColourFile {
  std::string digits;
  std::string path;
  bool png = false;
};

/// "frame-<digits>.color.png|jpg" -> digits and kind; nullopt for any other name.
std::optional<ColourFile> parse_colour_name(const std::string& name) {
  static const std::string prefix = "frame-";
  if (!name.starts_with(prefix)) return std::nullopt;
  const std::size_t dot = name.find('.', prefix.size());
  if (dot == std::string::npos || dot == prefix.size()) return std::nullopt;
  const std::string digits = name.substr(prefix.size(), dot - prefix.size());
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  const std::string rest = name.substr(dot);
  if (rest != ".color.png" && rest != ".color.jpg") return std::nullopt;
  return ColourFile{digits, {}, rest == ".color.png"};
}

/// Colour files keyed by frame number (PNG wins over JPEG for the same frame).
std::map<unsigned long long, ColourFile> list_colour_files(const std::string& folder) {
  std::map<unsigned long long, ColourFile> files;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    auto colour = parse_colour_name(it->path().filename().string());
    if (!colour) continue;
    unsigned long long n = 0;
    const auto [ptr, err] =
        std::from_chars(colour->digits.data(), colour->digits.data() + colour->digits.size(), n);
    if (err != std::errc() || ptr != colour->digits.data() + colour->digits.size())
      throw InputError(it->path().string() + ": frame number is too large");
    colour->path = it->path().string();
    auto [slot, inserted] = files.emplace(n, *colour);
    if (!inserted && colour->png) slot->second = *colour;
  }
  return files;
}

bool is_file(const std::string& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

Pose read_pose(const std::string& path) {
  return parse_seven_scenes_pose(read_text_file(path), path);
}

void choose_camera(IndexedDatasetSpec& spec, const std::string& folder, const DatasetConfig& config) {
  spec.camera = PinholeCamera{640, 480, 585.0, 585.0, 320.0, 240.0};
  spec.camera_source = "7-Scenes default intrinsics";
  const std::string file = (fs::path(folder) / "camera-intrinsics.txt").string();
  if (config.intrinsics || !is_file(file)) return;
  spec.camera = camera_from_matrix(parse_matrix(read_text_file(file), file, 3, 3), file);
  spec.camera_source = file;
}

}  // namespace

Pose parse_seven_scenes_pose(const std::string& text, const std::string& source) {
  return pose_from_matrix(parse_matrix(text, source, 4, 4), source);
}

bool looks_like_seven_scenes(const std::string& folder) {
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
    if (parse_colour_name(it->path().filename().string())) return true;
  return false;
}

std::unique_ptr<Dataset> open_seven_scenes_dataset(const std::string& folder, const DatasetConfig& config,
                                                   std::vector<std::string> warnings) {
  const auto colour = list_colour_files(folder);
  if (colour.empty()) throw InputError(folder + ": no 7-Scenes frame-XXXXXX.color.png/jpg file found");
  IndexedDatasetSpec spec;
  spec.layout = Layout::SevenScenes;
  spec.root = folder;
  spec.depth_scale = 1000.0;
  spec.colour_registered = false;  // 7-Scenes: RGB and depth cameras are not calibrated to each other
  const auto stem = [&](const ColourFile& c) { return (fs::path(folder) / ("frame-" + c.digits)).string(); };
  const bool has_poses = std::any_of(colour.begin(), colour.end(),
                                     [&](const auto& kv) { return is_file(stem(kv.second) + ".pose.txt"); });
  for (const auto& [n, c] : colour) {
    FrameRecord r{static_cast<double>(n) / kFrameRate, c.path, stem(c) + ".depth.png", std::nullopt};
    require_image_file(r.depth_path, c.path + " (its depth image)");
    if (has_poses) r.T_world_camera = read_pose(stem(c) + ".pose.txt");
    spec.frames.push_back(std::move(r));
  }
  choose_camera(spec, folder, config);
  spec.warnings = std::move(warnings);
  return make_indexed_dataset(std::move(spec), config);
}

}  // namespace fdslam::io
