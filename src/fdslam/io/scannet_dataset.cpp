#include "fdslam/io/scannet_dataset.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <tuple>
#include <vector>

#include "fdslam/core/error.hpp"
#include "fdslam/io/indexed_dataset.hpp"
#include "fdslam/io/matrix_text.hpp"
#include "fdslam/io/text_parse.hpp"

namespace fdslam::io {
namespace fs = std::filesystem;
namespace {

constexpr double kFrameRate = 30.0;  // timestamps are N / 30 s

struct NumberedFile {
  unsigned long long n = 0;
  std::string stem;  ///< the digits as written
  std::string path;
};

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

/// color/<digits>.jpg|png sorted by number; other files are ignored, two files of one number rejected.
std::vector<NumberedFile> list_colour(const fs::path& dir) {
  std::vector<NumberedFile> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string ext = p.extension().string();
    const std::string stem = p.stem().string();
    if ((ext != ".jpg" && ext != ".png") || stem.empty() ||
        !std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    NumberedFile f{0, stem, p.string()};
    const auto [ptr, err] = std::from_chars(stem.data(), stem.data() + stem.size(), f.n);
    if (err != std::errc() || ptr != stem.data() + stem.size())
      throw InputError(p.string() + ": frame number is too large");
    files.push_back(std::move(f));
  }
  std::sort(files.begin(), files.end(), [](const NumberedFile& a, const NumberedFile& b) {
    return std::tie(a.n, a.path) < std::tie(b.n, b.path);
  });
  for (std::size_t k = 1; k < files.size(); ++k)
    if (files[k].n == files[k - 1].n)
      throw InputError(files[k].path + ": same frame number as " + files[k - 1].path);
  return files;
}

void choose_camera(IndexedDatasetSpec& spec, const fs::path& folder, const DatasetConfig& config) {
  if (config.intrinsics) return;  // applied by make_indexed_dataset
  const std::string file = (folder / "intrinsic" / "intrinsic_depth.txt").string();
  spec.camera = camera_from_matrix(parse_matrix(read_text_file(file), file, 4, 4), file);
  spec.camera_source = file;
}

}  // namespace

std::optional<Pose> parse_scannet_pose(const std::string& text, const std::string& source) {
  const Mat4 M = parse_matrix(text, source, 4, 4);
  if (!M.allFinite()) return std::nullopt;
  return pose_from_matrix(M, source);
}

bool looks_like_scannet(const std::string& folder) {
  return is_dir(fs::path(folder) / "color") && is_dir(fs::path(folder) / "depth");
}

std::unique_ptr<Dataset> open_scannet_dataset(const std::string& folder, const DatasetConfig& config) {
  const fs::path root(folder);
  const auto colour = list_colour(root / "color");
  if (colour.empty())
    throw InputError((root / "color").string() + ": no colour image named N.jpg or N.png found");
  const bool has_poses = is_dir(root / "pose");
  IndexedDatasetSpec spec;
  spec.layout = Layout::ScanNet;
  spec.root = folder;
  spec.depth_scale = 1000.0;
  spec.resize_colour_to_depth = true;
  spec.colour_registered = false;  // a second camera with its own intrinsics, only resized to the depth
  for (const auto& c : colour) {
    FrameRecord r{static_cast<double>(c.n) / kFrameRate, c.path,
                  (root / "depth" / (c.stem + ".png")).string(), std::nullopt};
    require_image_file(r.depth_path, c.path + " (its depth image)");
    if (has_poses) {
      const std::string pose = (root / "pose" / (c.stem + ".txt")).string();
      r.T_world_camera = parse_scannet_pose(read_text_file(pose), pose);
    }
    spec.frames.push_back(std::move(r));
  }
  choose_camera(spec, root, config);
  return make_indexed_dataset(std::move(spec), config);
}

}  // namespace fdslam::io
