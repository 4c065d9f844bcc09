#pragma once
// A sub-map: its own TSDF in its own frame, anchored at its keyframe, T_world_submap.
#include <cstddef>
#include <memory>
#include <vector>

#include "fdslam/core/types.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/map/volume_handle.hpp"
#include "fdslam/pipeline/keyframe_images.hpp"

namespace fdslam::pipeline {

/// The frame that started a sub-map; its camera frame is the sub-map frame (T_submap_keyframe = I).
struct Keyframe {
  std::size_t frame_index = 0;
  double timestamp = 0.0;
  /// Its colour and depth: resident, compact or on disk like the volume; shared with the back-end's jobs.
  std::shared_ptr<KeyframeImages> images;
};

struct Submap {
  int id = 0;
  Pose T_world_submap = Pose::Identity();
  Keyframe keyframe;
  /// Resident, compact or on disk (map/volume_handle.hpp); shared with the back-end's jobs that read it.
  std::shared_ptr<map::VolumeHandle> volume;
  std::size_t first_frame = 0;  ///< frame range [first_frame, last_frame]
  std::size_t last_frame = 0;
  bool started_lost = false;  ///< started because tracking was lost (its pose is a guess until relocalised)
  /// With started_lost: seconds from the last tracked frame before it to its first frame (how long the
  /// camera moved unobserved; infinity when no frame before it was tracked).
  double unobserved_s = 0.0;
  /// Its pose relative to the map is known: false from a tracking loss (and for the sub-maps that follow it)
  /// until a frame is relocalised (pipeline/relocalisation.hpp). The frames of a sub-map that is never
  /// anchored have no known world pose.
  bool anchored = true;
  bool loaded = false;  ///< came from a saved map (System::adopt_map), not from this run's frames
};

/// Sub-maps' volumes by sub-map id, for readers on other threads (each pins what it reads).
using VolumeHandles = std::vector<std::shared_ptr<const map::VolumeHandle>>;

/// The anchored sub-maps (all with `include_unanchored`: their poses are guesses) resampled into one TSDF
/// in the world frame, each volume freed once fused (and decoded only then, when it is compact) so that
/// memory peaks near the larger of the sub-maps and the fused map instead of their sum. Every sub-map's
/// volume is released.
map::TsdfVolume fuse_and_release(std::vector<Submap>& submaps, const map::TsdfConfig& tsdf,
                                 bool include_unanchored = false);

}  // namespace fdslam::pipeline
