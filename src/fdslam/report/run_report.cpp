#include "fdslam/report/run_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/eval/trajectory_error.hpp"
#include "fdslam/io/ply.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/report/mesh_decimation.hpp"

namespace fdslam::report {

namespace internal {  // report_assets.cpp, generated at build time
std::string asset_page();
std::string asset_three();
std::string asset_orbit_controls();
}  // namespace internal

namespace {

using nlohmann::json;

bool exists(const std::string& path) {
  return std::filesystem::exists(path);
}

std::string base64(const void* data, std::size_t size) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const unsigned v = unsigned(b[i]) << 16 | (i + 1 < size ? unsigned(b[i + 1]) << 8 : 0u) |
                       (i + 2 < size ? unsigned(b[i + 2]) : 0u);
    out += table[v >> 18 & 63];
    out += table[v >> 12 & 63];
    out += i + 1 < size ? table[v >> 6 & 63] : '=';
    out += i + 2 < size ? table[v & 63] : '=';
  }
  return out;
}

/// timing.csv as columns by header name (numbers).
std::map<std::string, std::vector<double>> read_csv(const std::string& path) {
  std::map<std::string, std::vector<double>> columns;
  std::vector<std::string> names;
  io::for_each_data_line(io::read_text_file(path), [&](const std::string& line, std::size_t line_number) {
    const std::vector<std::string_view> fields = io::split_fields(line);
    if (names.empty()) {
      names.assign(fields.begin(), fields.end());
      return;
    }
    if (fields.size() != names.size())
      throw InputError(io::where(path, line_number) + ": " + std::to_string(fields.size()) +
                       " fields where the header has " + std::to_string(names.size()));
    for (std::size_t i = 0; i < fields.size(); ++i) {
      double v = 0.0;
      if (!io::parse_double(fields[i], v))
        throw InputError(io::where(path, line_number) + ": '" + std::string(fields[i]) + "' is not a number");
      columns[names[i]].push_back(v);
    }
  });
  if (names.empty()) throw InputError(path + ": empty (no header)");
  return columns;
}

/// A TUM trajectory file's poses; none for a missing file or one without data lines (a run in which no
/// frame has a pose writes only the header).
std::vector<io::StampedPose> read_trajectory_if_any(const std::string& path) {
  if (!exists(path)) return {};
  const std::string text = io::read_text_file(path);
  bool any = false;
  io::for_each_data_line(text, [&](const std::string&, std::size_t) { any = true; });
  return any ? io::parse_tum_trajectory(text, path) : std::vector<io::StampedPose>{};
}

/// The axis (0, 1, 2) along which the points vary least: "up" for a camera carried through a room.
int least_varying_axis(const std::vector<io::StampedPose>& poses) {
  if (poses.size() < 2) return 2;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), var = Eigen::Vector3d::Zero();
  for (const auto& p : poses) mean += p.T_world_camera.translation();
  mean /= double(poses.size());
  for (const auto& p : poses) var += (p.T_world_camera.translation() - mean).cwiseAbs2();
  int axis = 0;
  var.minCoeff(&axis);
  return axis;
}

json positions(const std::vector<io::StampedPose>& poses, const eval::Alignment* alignment = nullptr) {
  json out = json::array();
  for (const auto& p : poses) {
    const Eigen::Vector3d t =
        alignment ? alignment->apply(p.T_world_camera.translation()) : p.T_world_camera.translation();
    out.push_back({p.timestamp, t.x(), t.y(), t.z()});
  }
  return out;
}

json mesh_json(const TriangleMesh& source, const ReportConfig& config, ReportSummary& summary) {
  const TriangleMesh mesh = decimate(source, config.max_mesh_triangles);
  std::vector<float> xyz;
  std::vector<std::uint8_t> rgb;
  std::vector<std::uint32_t> indices;
  for (const auto& v : mesh.vertices) xyz.insert(xyz.end(), {v.x(), v.y(), v.z()});
  for (const auto& c : mesh.colours) rgb.insert(rgb.end(), {c.x(), c.y(), c.z()});
  for (const auto& t : mesh.triangles)
    indices.insert(indices.end(), {std::uint32_t(t.x()), std::uint32_t(t.y()), std::uint32_t(t.z())});
  summary.mesh_triangles = mesh.triangles.size();
  summary.source_triangles = source.triangles.size();
  return {{"positions", base64(xyz.data(), xyz.size() * sizeof(float))},
          {"colours", base64(rgb.data(), rgb.size())},
          {"indices", base64(indices.data(), indices.size() * sizeof(std::uint32_t))},
          {"triangles", mesh.triangles.size()},
          {"source_triangles", source.triangles.size()}};
}

/// submaps.txt rows: id first last stamp started_lost anchored tx ty tz qx qy qz qw [loaded].
json submaps_json(const std::string& path) {
  json out = json::array();
  if (!exists(path)) return out;
  io::for_each_data_line(io::read_text_file(path), [&](const std::string& line, std::size_t line_number) {
    const auto f = io::split_fields(line);
    std::vector<double> v(f.size());
    for (std::size_t i = 0; i < f.size(); ++i)
      if (!io::parse_double(f[i], v[i]))
        throw InputError(io::where(path, line_number) + ": '" + std::string(f[i]) + "' is not a number");
    if (v.size() < 13) throw InputError(io::where(path, line_number) + ": a sub-map row has 13 or 14 fields");
    out.push_back({{"id", int(v[0])},
                   {"first_frame", v[1]},
                   {"last_frame", v[2]},
                   {"started_lost", v[4] != 0.0},
                   {"anchored", v[5] != 0.0},
                   {"position", {v[6], v[7], v[8]}},
                   {"loaded", v.size() > 13 && v[13] != 0.0}});
  });
  return out;
}

/// JSON for a <script> element: every '<' as \u003c, so that neither "</script" nor "<!--" can occur.
std::string script_safe_json(const json& j) {
  std::string out;
  for (const char c : j.dump()) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out;
}

/// JavaScript source for a <script> element, which must not hold "</script" or "<!--" (three.js does not).
std::string script_safe_source(std::string text, const char* name) {
  if (text.find("</script") != std::string::npos || text.find("<!--") != std::string::npos)
    throw std::logic_error(std::string("the embedded ") + name + " holds '</script' or '<!--'");
  return text;
}

void replace_once(std::string& page, const std::string& key, const std::string& value) {
  const std::size_t at = page.find(key);
  if (at == std::string::npos) throw std::logic_error("report template lacks " + key);
  page.replace(at, key.size(), value);
}

}  // namespace

ReportSummary write_report(const std::string& run_dir, const ReportConfig& config) {
  ReportSummary summary;
  const std::string stats_path = run_dir + "/stats.json";
  if (!exists(stats_path))
    throw InputError(run_dir +
                     ": no stats.json (not the output folder of 'fdslam run', or a run that did not start)");
  json stats;
  try {
    stats = json::parse(io::read_text_file(stats_path));
  } catch (const json::exception& e) {
    throw InputError(stats_path + ": malformed (" + e.what() + ")");
  }
  const std::string timing_path = run_dir + "/timing.csv";
  if (!exists(timing_path)) throw InputError(run_dir + ": no timing.csv");
  const auto columns = read_csv(timing_path);
  json frames = json::object();
  for (const char* c : {"frame", "timestamp", "lost", "pyramid_ms", "tracking_ms", "integration_ms",
                        "raycast_ms", "total_ms"}) {
    if (!columns.count(c)) throw InputError(timing_path + ": no column '" + std::string(c) + "'");
    frames[c] = columns.at(c);
  }
  for (const char* c : {"rss_mb", "peak_rss_mb", "map_mb"})  // absent from the timing.csv of older builds
    if (columns.count(c)) frames[c] = columns.at(c);
  summary.frames = columns.at("frame").size();

  json data = {{"run", std::filesystem::path(run_dir).lexically_normal().filename().string()},
               {"stats", stats},
               {"frames", frames},
               {"submaps", submaps_json(run_dir + "/submaps.txt")}};
  const std::string trajectory_path = run_dir + "/trajectory.txt";
  const auto trajectory = read_trajectory_if_any(trajectory_path);
  data["trajectory"] = positions(trajectory);
  data["up_axis"] = least_varying_axis(trajectory);
  const std::string gt_path = run_dir + "/groundtruth.txt";
  if (exists(gt_path) && trajectory.size() >= 3) {
    const auto groundtruth = read_trajectory_if_any(gt_path);
    try {
      const eval::AteResult ate = eval::evaluate_ate(groundtruth, trajectory);
      data["groundtruth"] = positions(groundtruth);
      data["aligned"] = positions(trajectory, &ate.T_groundtruth_estimate);
      json errors = json::array();
      for (std::size_t i = 0; i < ate.errors.size(); ++i)
        errors.push_back({ate.timestamps[i], ate.errors[i]});
      data["errors"] = errors;
      data["up_axis"] = least_varying_axis(groundtruth);
      summary.ground_truth = true;
    } catch (const InputError&) {  // too few matching stamps: the page shows the trajectory alone
    }
  }
  const std::string mesh_path = run_dir + "/mesh.ply";
  if (exists(mesh_path)) data["mesh"] = mesh_json(io::read_ply(mesh_path), config, summary);

  std::string page = internal::asset_page();
  // Last placeholder first: each one found is then the template's, never text put in before it.
  replace_once(page, "/*ORBIT_CONTROLS_JS*/",
               script_safe_source(internal::asset_orbit_controls(), "OrbitControls.js"));
  replace_once(page, "/*THREE_JS*/", script_safe_source(internal::asset_three(), "three.js"));
  replace_once(page, "/*FDSLAM_DATA*/", script_safe_json(data));
  summary.path = run_dir + "/report.html";
  io::write_text_file_atomically(summary.path, page);
  summary.bytes = page.size();
  return summary;
}

}  // namespace fdslam::report
