#pragma once
// Microsoft 7-Scenes layout: frame-XXXXXX.color.{png,jpg}, frame-XXXXXX.depth.png (millimetres, 0 and 65535
// invalid), frame-XXXXXX.pose.txt (4x4 camera-to-world, row-major), optional camera-intrinsics.txt (3x3 K).
#include <memory>
#include <string>
#include <vector>

#include "fdslam/core/types.hpp"
#include "fdslam/io/dataset.hpp"

namespace fdslam::io {

/// Parses a 7-Scenes pose file (16 numbers, the row-major 4x4 T_world_camera) and orthonormalises its
/// rotation (the files are orthonormal only to ~5e-5). Throws InputError naming `source` (and the line for
/// a field that is not a number) for anything but 16 numbers, a NaN / inf, a last row other than 0 0 0 1,
/// or a rotation with |R^T R - I| > 1e-2 (see matrix_text.hpp). Thread-safety: pure.
Pose parse_seven_scenes_pose(const std::string& text, const std::string& source);

/// True when `folder` holds at least one frame-<digits>.color.png / .jpg file (the defining feature).
bool looks_like_seven_scenes(const std::string& folder);

/// Opens a 7-Scenes sequence folder. Frames are the frame-N.color.* files sorted by N (PNG preferred when
/// both PNG and JPEG exist); timestamp = N / 30 s. Each needs frame-N.depth.png; poses are read when opened:
/// when any frame-*.pose.txt exists every frame needs one, otherwise the sequence has no ground truth.
/// Intrinsics: config.intrinsics, else camera-intrinsics.txt, else 585/585/320/240. Depth scale 1000.
/// Throws InputError naming the file for anything missing or malformed.
/// `warnings` are handed on to Dataset::warnings (e.g. what the layout detection ignored).
std::unique_ptr<Dataset> open_seven_scenes_dataset(const std::string& folder, const DatasetConfig& config,
                                                   std::vector<std::string> warnings = {});

}  // namespace fdslam::io
