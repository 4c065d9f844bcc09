#pragma once
// Writes the synthetic sequence as a TUM RGB-D folder, so the TUM reader serves it.
#include <cstddef>
#include <functional>
#include <string>

#include "fdslam/sim/synth_config.hpp"

namespace fdslam::sim {

/// Called after each batch of frames with (frames written, total frames), on the calling thread.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

/// Renders config.frames frames of make_synth_scene(config) along its loop (trajectory) and writes, under
/// out_dir (created if needed):
///   rgb/<ts>.png, depth/<ts>.png (16-bit, config.depth_scale units per metre, 0 = invalid),
///   rgb.txt, depth.txt ('timestamp filename' lines under TUM's '#' headers), associations.txt
///   ('ts rgb/ts.png ts depth/ts.png'), groundtruth.txt (TUM trajectory), camera.txt ('fx fy cx cy' on one
///   line), scene_mesh.ply (ground-truth surface, binary PLY) and SOURCE.txt (what this is).
/// Timestamps: config.start_time + i / config.fps seconds, written with 6 decimals.
/// Frames are rendered in parallel (TBB); the output does not depend on the thread count.
/// Throws InputError for a bad config or when the folder or a file cannot be written.
void write_sequence(const std::string& out_dir, const SynthConfig& config,
                    const ProgressCallback& progress = {});

/// The timestamp of frame i as written ("%.6f").
std::string frame_timestamp(const SynthConfig& config, std::size_t i);

}  // namespace fdslam::sim
