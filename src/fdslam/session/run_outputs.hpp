#pragma once
// The files of a run's output folder: a run never leaves a stale mix of two runs, and a run
// that is killed keeps what it had.
#include <string>
#include <vector>

#include "fdslam/core/triangle_mesh.hpp"
#include "fdslam/pipeline/system.hpp"

namespace fdslam::session {

/// The files a run writes; prepare_output_folder removes exactly these.
const std::vector<std::string>& run_output_files();

/// Makes `folder` ready for a run before any work: creates it, or, when it holds an earlier run's outputs,
/// removes them all (returns a sentence saying so, else ""). Throws InputError naming the folder when it is
/// empty, a file, not writable, or holds files that are not a run's (which it will not delete).
std::string prepare_output_folder(const std::string& folder);
/// The same for --save-map's folder: an earlier saved map's files (manifest.json, submap_*.tsdf,
/// keyframe_*.png) are removed, anything else is refused.
std::string prepare_map_folder(const std::string& folder);

/// --out of a command that writes one mesh (mesh, fuse): refused (InputError) when it is a folder.
void check_mesh_output(const std::string& path);
/// The mesh as PLY into `path`, its folder created first.
void write_mesh_output(const std::string& path, const TriangleMesh& mesh);

/// timing.csv: one line per processed frame.
/// Memory after a frame (MB): the process's resident set now and its peak so far, and the sub-maps' bytes.
struct FrameMemory {
  double rss_mb = 0.0, peak_rss_mb = 0.0, map_mb = 0.0;
};
/// `memory`: one per frame, in the same order.
std::string timing_csv(const std::vector<pipeline::FrameRecord>& frames,
                       const std::vector<FrameMemory>& memory);
/// submaps.txt: one line per sub-map with T_world_submap.
std::string submaps_text(const pipeline::System& system);
/// lost_frames.txt: frames the tracker lost and frames of sub-maps never anchored.
std::string lost_frames_text(const pipeline::System& system);

}  // namespace fdslam::session
