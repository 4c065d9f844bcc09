#include "fdslam/io/tum_dataset.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "fdslam/core/error.hpp"
#include "fdslam/io/association.hpp"
#include "fdslam/io/indexed_dataset.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/io/trajectory_io.hpp"

namespace fdslam::io {
namespace fs = std::filesystem;
namespace {

double parse_timestamp(std::string_view field, const std::string& context) {
  double t = 0.0;
  if (!parse_double(field, t))
    throw InputError(context + ": timestamp '" + std::string(field) + "' is not a number");
  if (!std::isfinite(t)) throw InputError(context + ": timestamp is not finite");
  return t;
}

void require_increasing(double t, const std::optional<double>& previous, const std::string& context) {
  if (previous && !(t > *previous))
    throw InputError(context +
                     ": timestamp is not greater than the previous one (timestamps must strictly increase)");
}

bool mentions_depth(std::string_view path) {
  std::string lower(path);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower.find("depth") != std::string::npos;
}

/// First line of `path` (reading at most 64 KiB) that is not a comment or blank.
std::string first_data_line(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t read = 0;
  while (read < 65536 && std::getline(in, line)) {
    if (read == 0) line = strip_utf8_bom(line);
    read += line.size() + 1;
    if (!is_comment_or_blank(line)) return line;
  }
  return {};
}

bool looks_like_associations(const fs::path& path) {
  const std::string line = first_data_line(path);
  const auto fields = split_fields(line);
  double v = 0.0;
  return fields.size() == 4 && parse_double(fields[0], v) && parse_double(fields[2], v) &&
         !parse_double(fields[1], v) && !parse_double(fields[3], v);
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

/// Regular files of `folder`, sorted by name; empty when it cannot be listed.
std::vector<fs::path> sorted_files(const std::string& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
    if (is_file(it->path())) files.push_back(it->path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string join(const std::string& folder, const std::string& relative) {
  return (fs::path(folder) / relative).string();
}

std::vector<FrameRecord> frames_from_associations(const std::string& folder, const std::string& file) {
  std::vector<FrameRecord> frames;
  for (const auto& a : parse_associations(read_text_file(file), file)) {
    FrameRecord r{a.colour_timestamp, join(folder, a.colour_path), join(folder, a.depth_path), std::nullopt};
    require_image_file(r.colour_path, where(file, a.line));
    require_image_file(r.depth_path, where(file, a.line));
    frames.push_back(std::move(r));
  }
  return frames;
}

std::vector<TimestampedFile> read_list(const std::string& folder, const std::string& name) {
  const std::string file = join(folder, name);
  auto list = parse_tum_file_list(read_text_file(file), file);
  for (const auto& entry : list) require_image_file(join(folder, entry.path), where(file, entry.line));
  return list;
}

std::vector<double> timestamps_of(const std::vector<TimestampedFile>& list) {
  std::vector<double> t;
  for (const auto& e : list) t.push_back(e.timestamp);
  return t;
}

std::vector<FrameRecord> frames_from_lists(const std::string& folder, double max_difference) {
  const auto rgb = read_list(folder, "rgb.txt");
  const auto depth = read_list(folder, "depth.txt");
  const auto matches = associate_timestamps(timestamps_of(rgb), timestamps_of(depth), max_difference);
  if (matches.empty()) {
    std::ostringstream message;
    message << join(folder, "rgb.txt") << ", " << join(folder, "depth.txt")
            << ": no colour/depth pair within " << max_difference << " s";
    throw InputError(message.str());
  }
  std::vector<FrameRecord> frames;
  for (const auto& [i, j] : matches)
    frames.push_back(
        {rgb[i].timestamp, join(folder, rgb[i].path), join(folder, depth[j].path), std::nullopt});
  return frames;
}

std::string ground_truth_file(const std::string& folder, Layout layout) {
  const std::string tum = join(folder, "groundtruth.txt");
  const std::string icl = find_freiburg_ground_truth(folder);
  if (layout == Layout::IclNuim && !icl.empty()) return icl;
  if (is_file(tum)) return tum;
  return icl;
}

/// Attaches the poses of `file` to the frames within `max_difference` s; returns a warning when the file
/// has poses but none matches a frame (another sequence's file, or timestamps in other units), else "".
std::string attach_ground_truth(std::vector<FrameRecord>& frames, const std::string& file,
                                double max_difference) {
  const auto poses = read_tum_trajectory(file);
  std::vector<double> frame_t, pose_t;
  for (const auto& f : frames) frame_t.push_back(f.timestamp);
  for (const auto& p : poses) pose_t.push_back(p.timestamp);
  const auto matches = associate_timestamps(frame_t, pose_t, max_difference);
  for (const auto& [i, j] : matches) frames[i].T_world_camera = poses[j].T_world_camera;
  if (!matches.empty() || poses.empty() || frames.empty()) return {};
  std::ostringstream w;
  w << std::fixed << std::setprecision(3) << file << ": none of its " << poses.size() << " poses ("
    << pose_t.front() << " .. " << pose_t.back() << " s) is within " << max_difference << " s of a frame ("
    << frame_t.front() << " .. " << frame_t.back() << " s): no ground truth (another sequence's file?)";
  return w.str();
}

void apply_camera(IndexedDatasetSpec& spec, CameraPreset preset, const std::string& why) {
  const CameraModel model = tum_camera(preset);
  spec.camera = model.camera;
  spec.distortion = model.distortion;
  spec.depth_correction = model.depth_correction;
  spec.camera_source = model.name + " preset (" + why + ")";
  spec.camera_fixes_size = true;
}

/// An explicit preset; else the camera file; else (auto) the preset the folder name names; else the
/// layout's default. DatasetConfig's overrides are applied afterwards by make_indexed_dataset.
void choose_camera(IndexedDatasetSpec& spec, const std::string& folder, const DatasetConfig& config) {
  spec.camera = spec.layout == Layout::IclNuim ? icl_default_camera() : tum_default_camera();
  spec.camera_source = to_string(spec.layout) + " default intrinsics";
  const CameraPreset preset = config.camera_preset;
  if (preset != CameraPreset::Auto && preset != CameraPreset::None) {
    apply_camera(spec, preset, "asked for");
    return;
  }
  if (config.intrinsics) return;  // applied by make_indexed_dataset; the files are not read
  for (const char* name : {"camera.txt", "intrinsics.txt"}) {
    const std::string file = join(folder, name);
    if (!is_file(file)) continue;
    spec.camera = parse_camera_file(read_text_file(file), file, &spec.distortion);
    spec.camera_source = file;
    return;
  }
  if (preset == CameraPreset::Auto && spec.layout == Layout::Tum)
    if (const auto named = tum_camera_in_name(folder))
      apply_camera(spec, *named, "picked from the folder name");
}

}  // namespace

std::vector<TimestampedFile> parse_tum_file_list(const std::string& text, const std::string& source) {
  std::vector<TimestampedFile> list;
  for_each_data_line(text, [&](const std::string& line, std::size_t line_number) {
    const std::string context = where(source, line_number);
    const auto fields = split_fields(line);
    if (fields.size() != 2)
      throw InputError(context + ": expected 2 fields 'timestamp filename', found " +
                       std::to_string(fields.size()));
    const double t = parse_timestamp(fields[0], context);
    require_increasing(t, list.empty() ? std::nullopt : std::optional(list.back().timestamp), context);
    list.push_back({t, std::string(fields[1]), line_number});
  });
  if (list.empty()) throw InputError(source + ": no entry found (empty list file)");
  return list;
}

std::vector<AssociatedFiles> parse_associations(const std::string& text, const std::string& source) {
  std::vector<AssociatedFiles> list;
  for_each_data_line(text, [&](const std::string& line, std::size_t line_number) {
    const std::string context = where(source, line_number);
    const auto f = split_fields(line);
    if (f.size() != 4)
      throw InputError(context + ": expected 4 fields 'timestamp path timestamp path', found " +
                       std::to_string(f.size()));
    const bool depth_first = mentions_depth(f[1]) && !mentions_depth(f[3]);
    const std::size_t c = depth_first ? 2 : 0;
    const std::size_t d = depth_first ? 0 : 2;
    AssociatedFiles a{parse_timestamp(f[c], context), std::string(f[c + 1]), parse_timestamp(f[d], context),
                      std::string(f[d + 1]), line_number};
    require_increasing(a.colour_timestamp,
                       list.empty() ? std::nullopt : std::optional(list.back().colour_timestamp), context);
    list.push_back(std::move(a));
  });
  if (list.empty()) throw InputError(source + ": no entry found (empty associations file)");
  return list;
}

PinholeCamera parse_camera_file(const std::string& text, const std::string& source, Distortion* distortion) {
  std::optional<PinholeCamera> found;  // the first data line holds the intrinsics; later lines are ignored
  for_each_data_line(text, [&](const std::string& line, std::size_t line_number) {
    if (found) return;
    const auto f = split_fields(line);
    PinholeCamera camera;
    Distortion d;
    double* out[9] = {&camera.fx, &camera.fy, &camera.cx, &camera.cy, &d.k1, &d.k2, &d.p1, &d.p2, &d.k3};
    if (f.size() != 4 && f.size() != 9)
      throw InputError(where(source, line_number) +
                       ": expected 4 values 'fx fy cx cy' or 9 'fx fy cx cy k1 k2 p1 p2 k3', found " +
                       std::to_string(f.size()));
    for (std::size_t k = 0; k < f.size(); ++k)
      if (!parse_double(f[k], *out[k]))
        throw InputError(where(source, line_number) + ": '" + std::string(f[k]) + "' is not a number");
    camera.validate(where(source, line_number));
    d.validate(where(source, line_number));
    if (!d.none() && !distortion)
      throw InputError(where(source, line_number) + ": lens distortion is not supported here");
    if (distortion) *distortion = d;
    found = camera;
  });
  if (!found) throw InputError(source + ": no 'fx fy cx cy' line found");
  return *found;
}

PinholeCamera tum_default_camera() {
  return PinholeCamera{640, 480, 525.0, 525.0, 319.5, 239.5};
}
PinholeCamera icl_default_camera() {
  return PinholeCamera{640, 480, 481.2, 480.0, 319.5, 239.5};
}

std::string find_associations_file(const std::string& folder) {
  for (const char* name :
       {"associations.txt", "associations_tum.txt", "associate.txt", "assoc.txt", "rgbd_assoc.txt"})
    if (is_file(join(folder, name))) return join(folder, name);
  for (const auto& file : sorted_files(folder))
    if (file.extension() == ".txt" && looks_like_associations(file)) return file.string();
  return {};
}

std::string find_freiburg_ground_truth(const std::string& folder) {
  for (const auto& file : sorted_files(folder)) {
    const std::string name = file.filename().string();
    if (name.size() > 12 && name.ends_with(".gt.freiburg")) return file.string();
  }
  return {};
}

std::unique_ptr<Dataset> open_tum_dataset(const std::string& folder, const DatasetConfig& config,
                                          Layout layout) {
  validate_config(config);
  IndexedDatasetSpec spec;
  spec.layout = layout;
  spec.root = folder;
  spec.depth_scale = 5000.0;
  const std::string associations = find_associations_file(folder);
  spec.frames = associations.empty() ? frames_from_lists(folder, config.max_time_difference)
                                     : frames_from_associations(folder, associations);
  const std::string gt = ground_truth_file(folder, layout);
  if (!gt.empty())
    if (std::string w = attach_ground_truth(spec.frames, gt, config.max_time_difference); !w.empty())
      spec.warnings.push_back(std::move(w));
  choose_camera(spec, folder, config);
  return make_indexed_dataset(std::move(spec), config);
}

}  // namespace fdslam::io
