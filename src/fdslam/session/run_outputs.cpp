#include "fdslam/session/run_outputs.hpp"

#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "fdslam/core/error.hpp"
#include "fdslam/io/ply.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/pipeline/map_archive.hpp"

namespace fdslam::session {
namespace fs = std::filesystem;

const std::vector<std::string>& run_output_files() {
  static const std::vector<std::string> files{"config.yaml", "trajectory.txt", "lost_frames.txt",
                                              "submaps.txt", "timing.csv",     "stats.json",
                                              "mesh.ply",    "groundtruth.txt", "report.html"};
  return files;
}

namespace {

bool is_run_output(const fs::path& p) {
  const auto& files = run_output_files();
  const std::string name = p.filename().string();
  return std::find(files.begin(), files.end(), name) != files.end() ||
         (name.size() > 4 && name.rfind(".tmp") == name.size() - 4);  // a killed run's half-written file
}

/// prepare_output_folder for `option`'s folder, whose own files `ours` recognises (`whose`: "an fdslam
/// run's").
std::string prepare_folder(const std::string& folder, const std::string& option,
                           bool (*ours)(const fs::path&), const std::string& whose,
                           const std::string& earlier) {
  if (folder.empty()) throw InputError(option + " is empty: give an output folder");
  std::error_code ec;
  const fs::path dir(folder);
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(option + " " + folder + " is a file, not a folder");
  std::string said;
  if (fs::is_directory(dir, ec)) {
    std::vector<fs::path> old, foreign;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      (ours(entry.path()) ? old : foreign).push_back(entry.path());
    if (ec) throw InputError(option + " " + folder + ": cannot be read (" + ec.message() + ")");
    if (!foreign.empty())
      throw InputError(option + " " + folder + " holds files that are not " + whose + " (" +
                       foreign.front().filename().string() +
                       (foreign.size() > 1 ? " and " + std::to_string(foreign.size() - 1) + " more" : "") +
                       "): choose a new or empty folder");
    for (const fs::path& p : old) {
      fs::remove(p, ec);
      if (ec)
        throw InputError(p.string() + ": cannot remove the " + earlier + "'s file (" + ec.message() + ")");
    }
    if (!old.empty())
      said = "replacing the " + earlier + " in " + folder + " (its " + std::to_string(old.size()) +
             " files are removed)";
  } else {
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
      throw InputError(option + " " + folder + ": cannot create the folder (" +
                       (ec ? ec.message() : std::string("not a folder")) + ")");
  }
  if (access(folder.c_str(), W_OK) != 0)
    throw InputError(option + " " + folder + ": the folder is not writable");
  return said;
}

bool is_map_file(const fs::path& p) {
  return pipeline::is_saved_map_file(p.filename().string());
}

}  // namespace

std::string prepare_output_folder(const std::string& folder) {
  return prepare_folder(folder, "--out", is_run_output, "an fdslam run's", "earlier run");
}

std::string prepare_map_folder(const std::string& folder) {
  return prepare_folder(folder, "--save-map", is_map_file, "a saved map's", "earlier map");
}

void check_mesh_output(const std::string& path) {
  if (fs::is_directory(path)) throw InputError("--out " + path + " is a folder: give a .ply file");
}

void write_mesh_output(const std::string& path, const TriangleMesh& mesh) {
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) io::make_folder(parent.string());
  io::write_ply(path, mesh);
}

std::string timing_csv(const std::vector<pipeline::FrameRecord>& frames,
                       const std::vector<FrameMemory>& memory) {
  assert(memory.size() == frames.size() && "timing_csv: one FrameMemory per frame");
  std::ostringstream out;
  out << "frame,timestamp,submap,lost,feature_checked,feature_guess,wide_search,inliers,inlier_fraction,"
         "overlap_agreement,widened_gate,gain,iterations,model_raycast,pyramid_ms,tracking_ms,"
         "integration_ms,raycast_ms,total_ms,rss_mb,peak_rss_mb,map_mb\n";
  out << std::fixed << std::setprecision(3);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const pipeline::FrameRecord& f = frames[i];
    out << f.index << "," << std::setprecision(6) << f.timestamp << std::setprecision(3) << "," << f.submap
        << "," << (f.lost ? 1 : 0) << "," << (f.feature_checked ? 1 : 0) << "," << (f.feature_guess ? 1 : 0)
        << "," << (f.wide_search ? 1 : 0) << "," << f.inliers << "," << f.inlier_fraction << ","
        << f.overlap_agreement << "," << (f.widened_normal_gate ? 1 : 0) << "," << f.photometric_gain << ","
        << f.iterations << "," << f.model_raycasts << "," << f.timing.pyramid << "," << f.timing.tracking
        << "," << f.timing.integration << "," << f.timing.raycast << "," << f.timing.total << ","
        << std::setprecision(1) << memory[i].rss_mb << "," << memory[i].peak_rss_mb << "," << memory[i].map_mb
        << std::setprecision(3) << "\n";
  }
  return out.str();
}

std::string submaps_text(const pipeline::System& system) {
  std::ostringstream out;
  out << "# id first_frame last_frame keyframe_timestamp started_lost anchored tx ty tz qx qy qz qw loaded  "
         "(T_world_submap; loaded: from --map, its frames another run's)\n";
  out << std::setprecision(9);
  for (const auto& s : system.submaps()) {
    const Quat q(s.T_world_submap.linear());
    const Vec3 t = s.T_world_submap.translation();
    out << s.id << " " << s.first_frame << " " << s.last_frame << " " << std::fixed << std::setprecision(6)
        << s.keyframe.timestamp << std::defaultfloat << std::setprecision(9) << " "
        << (s.started_lost ? 1 : 0) << " " << (s.anchored ? 1 : 0) << " " << t.x() << " " << t.y() << " "
        << t.z() << " " << q.x() << " " << q.y() << " " << q.z() << " " << q.w() << " " << (s.loaded ? 1 : 0)
        << "\n";
  }
  return out.str();
}

namespace {

std::string dashed(std::string s) {
  std::replace(s.begin(), s.end(), ' ', '-');
  return s;
}

}  // namespace

std::string lost_frames_text(const pipeline::System& system) {
  std::ostringstream out;
  out << "# frame timestamp submap reason in_trajectory\n" << std::fixed;
  for (const auto& f : system.frames()) {
    if (system.pose_known(f) && !f.lost) continue;
    out << f.index << " " << std::setprecision(6) << f.timestamp << " " << f.submap << " "
        << (f.lost ? dashed(odometry::to_string(f.lost_reason)) : std::string("unanchored-submap")) << " "
        << (system.pose_known(f) ? 1 : 0) << "\n";
  }
  return out.str();
}

}  // namespace fdslam::session
