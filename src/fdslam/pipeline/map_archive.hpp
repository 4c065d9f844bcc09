#pragma once
// A saved map: a folder that a later session loads to continue or localise in it.
//
//   manifest.json          format "fdslam-map", format_version, the camera, and per sub-map its pose
//                          (T_world_submap), frame range, flags and files with their sizes and XXH64
//   submap_<id>.tsdf       the sub-map's TSDF (map/volume_codec.hpp: allocated blocks, zstd)
//   keyframe_<id>.png      its keyframe's colour (RGB, lossless)
//   keyframe_<id>.depth.png  its keyframe's depth, 16-bit at 1/5000 m (TUM's scale: 0.1 mm rounding)
//
// A manifest of another format version is refused; a file whose size or checksum differs from the
// manifest's is named (truncated, corrupted or replaced), never read wrongly.
//
// Thread-safety: save_map reads the sub-maps only (run it after System::finish(), when no back-end job
// reads them either).
#include <cstdint>
#include <string>
#include <vector>

#include "fdslam/core/camera.hpp"
#include "fdslam/map/volume_codec.hpp"
#include "fdslam/pipeline/submap.hpp"

namespace fdslam::pipeline {

/// The manifest's format version this build writes and reads.
inline constexpr int kMapFormatVersion = 1;

/// A map as loaded: the camera it was built with and its sub-maps (volumes, poses, keyframes).
struct MapArchive {
  PinholeCamera camera;
  /// The data-set folder of the run that saved it ("" when not recorded): its keyframes' frame_index
  /// values are that data set's frame indices.
  std::string dataset;
  std::vector<Submap> submaps;
};

/// `tsdf` with the voxel size, truncation and weight cap of the map's volumes (the first one's: a map is
/// saved from one run), for the sub-maps a run adds to it; `tsdf` itself for a map without volumes.
map::TsdfConfig with_map_geometry(map::TsdfConfig tsdf, const MapArchive& map);

/// Writes the sub-maps (those with a volume) and the camera into `folder` (created if missing; files of
/// an earlier save there are replaced). Each file goes through a temporary and a rename; the manifest
/// last, so a folder without manifest.json is an unfinished save. Throws InputError naming the file that
/// cannot be written.
/// Returns the bytes written.
/// `dataset`: the data-set folder the sub-maps were built from (MapArchive::dataset), "" for none.
std::uintmax_t save_map(const std::vector<Submap>& submaps, const PinholeCamera& camera,
                        const std::string& folder, const map::VolumeCodecConfig& codec = {},
                        const std::string& dataset = "");

/// Whether a file name is one save_map writes (manifest.json, submap_*.tsdf, keyframe_*.png) or its
/// temporary (*.tmp).
bool is_saved_map_file(const std::string& name);

/// Loads a map saved by save_map; the volumes take `tsdf`'s integration settings and their stored voxel
/// size, truncation and weight cap. Throws InputError naming the folder or file for a missing manifest,
/// another format version, a malformed manifest, or a file that is missing or differs from the manifest.
MapArchive load_map(const std::string& folder, const map::TsdfConfig& tsdf = {});

}  // namespace fdslam::pipeline
