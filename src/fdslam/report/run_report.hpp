#pragma once
// report.html of a run folder: one self-contained page (it opens from disk, with no network)
// with the trajectory from above against the ground truth, the translation error over time with the lost
// and relocalised frames marked, the time per frame by stage, the sub-maps and loop candidates, the
// stats.json figures, and an interactive 3-D view of the (decimated) mesh and the trajectory (three.js,
// compiled in).
#include <cstddef>
#include <string>

namespace fdslam::report {

struct ReportConfig {
  std::size_t max_mesh_triangles = 200000;  ///< the 3-D view's mesh is decimated to at most this many
};

/// What write_report put into the page.
struct ReportSummary {
  std::string path;                  ///< RUN_DIR/report.html
  std::size_t frames = 0;            ///< rows of timing.csv
  bool ground_truth = false;         ///< groundtruth.txt was there (and matched the trajectory)
  std::size_t mesh_triangles = 0;    ///< in the page (0: no mesh.ply)
  std::size_t source_triangles = 0;  ///< in mesh.ply
  std::size_t bytes = 0;             ///< of report.html
};

/// Reads the outputs of `fdslam run` in `run_dir` (stats.json and timing.csv are needed; trajectory.txt,
/// groundtruth.txt, lost_frames.txt, submaps.txt and mesh.ply are used when there) and writes
/// run_dir/report.html (replaced whole). Throws InputError naming the file that is missing or malformed.
ReportSummary write_report(const std::string& run_dir, const ReportConfig& config = {});

}  // namespace fdslam::report
