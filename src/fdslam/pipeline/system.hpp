#pragma once
// The SLAM system: combines the pipeline's stages, frame by frame.
//
//   frame ─▶ Frontend: pyramid, tracking against the model (feature check, wide search) ─▶ T_world_camera
//              │ tracked or lost
//              ▼
//            Atlas: integrate into the active sub-map, or start a new one (the keyframe thresholds, or a
//              │    loss: an unanchored segment) ─▶ Frontend ray-casts the model for the next frame
//              ├─▶ Relocaliser (unanchored segment): the frame against the keyframes; a closed sub-map by
//              │     its descriptors, on a task ─▶ Atlas::anchor_segment
//              └─▶ BackendLink (closed sub-map of an anchored segment) ─▶ back-end thread: ORB map, bundle
//                    adjustment, LoopCloser's search ─▶ published poses ─▶ Atlas
//   --localise-only: Localiser (Frontend + Relocaliser against a loaded, unchanging Atlas) instead.
//
// Each stage owns its state; System owns the stages and passes each call the stages it reads. Frames store
// T_submap_camera, so moving a sub-map moves its frames (docs/design.md).
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fdslam/backend/sparse_backend.hpp"
#include "fdslam/core/camera.hpp"
#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/pipeline/atlas.hpp"
#include "fdslam/pipeline/backend_link.hpp"
#include "fdslam/pipeline/config.hpp"
#include "fdslam/pipeline/frame_record.hpp"
#include "fdslam/pipeline/frontend.hpp"
#include "fdslam/pipeline/localiser.hpp"
#include "fdslam/pipeline/loop_closer.hpp"
#include "fdslam/pipeline/map_archive.hpp"
#include "fdslam/pipeline/map_memory.hpp"
#include "fdslam/pipeline/place_recognition.hpp"
#include "fdslam/pipeline/relocaliser.hpp"
#include "fdslam/pipeline/submap.hpp"
#include "fdslam/pipeline/verification.hpp"

namespace fdslam::pipeline {

/// Not thread-safe: one thread calls process() and finish(); the accessors read the state they leave. The
/// back-end's worker thread and the descriptor relocalisation's task read closed sub-maps only (const
/// ray-casts, cloud extraction); their results (optimised poses, a relocalisation) are applied by process()
/// and finish() on the caller's thread.
class System {
 public:
  /// `camera`: the input frames' camera. Throws InputError for a bad config or camera.
  System(const PipelineConfig& config, const PinholeCamera& camera);

  /// Starts the run inside a saved map (pipeline/map_archive.hpp), before the first frame. The map's
  /// anchored sub-maps become closed, anchored sub-maps of this run (renumbered 0, 1, ... in their order;
  /// unanchored ones, whose poses were guesses, are left out), and its world frame is this run's. The first
  /// frame then starts an unanchored sub-map at the map's origin, which the relocalisation after a loss
  /// anchors: a frame's ORB against the loaded keyframes, the learned descriptors when the sub-map closes,
  /// or an accepted loop at the end. New sub-maps take the map's voxel size, truncation and weight cap.
  /// A run that never relocalises keeps the loaded map as the map (keep_the_largest_map does not replace
  /// it), so its frames have no known pose. Returns the number of sub-maps adopted. Throws InputError when
  /// the map's camera is not the run's, or when it has no anchored sub-map.
  std::size_t adopt_map(MapArchive map);
  /// The configuration in use: the constructor's, with a loaded map's voxel size, truncation and weight cap
  /// (adopt_map), and no back-end when localising only.
  const PipelineConfig& config() const { return config_; }
  /// Sub-maps adopted from a saved map (the first ones); 0 without adopt_map.
  std::size_t loaded_submaps() const { return atlas_.loaded_submaps(); }
  /// A frame was relocalised against the loaded map, or a sub-map of this run joined it.
  bool found_loaded_map() const { return atlas_.found_loaded_map(); }

  /// Processes the next frame (images of the camera's size; throws InputError otherwise).
  const FrameRecord& process(const RgbdFrame& frame);
  /// How finish() ends a run: Complete hands the last sub-map to the back-end (its bundle adjustment and
  /// loop search: a cloud of the whole sub-map) and runs the final global bundle adjustment; Prompt (a run
  /// stopped early, e.g. its map past the memory limit) skips both and only waits for the jobs queued.
  enum class Finish { Complete, Prompt };
  /// End of the sequence: as `how` says, then applies the back-end's poses, anchors segments that accepted
  /// loops tie to the map, and keeps the largest map (largest_map_kept).
  void finish(Finish how = Finish::Complete);
  /// The back-end's per-keyframe reports and errors (empty without a back-end).
  std::vector<backend::KeyframeReport> backend_reports() const { return backend_.reports(); }
  std::vector<std::string> backend_errors() const { return backend_.errors(); }
  /// Every loop candidate (dense near the pose guess, and learned), and the learned path's per-sub-map
  /// times (empty without the back-end / place recognition).
  std::vector<LoopCandidate> loop_candidates() const { return loop_closer_.candidates(); }
  std::vector<PlaceTiming> place_timings() const { return loop_closer_.timings(); }

  /// The sub-maps, the frames and their anchoring (Atlas); the accessors below read it.
  const Atlas& atlas() const { return atlas_; }
  const std::vector<FrameRecord>& frames() const { return atlas_.frames(); }
  const std::vector<Submap>& submaps() const { return atlas_.submaps(); }
  std::size_t lost_frames() const { return atlas_.lost_frames(); }
  Pose T_world_camera(const FrameRecord& record) const { return atlas_.T_world_camera(record); }
  /// The frame's world pose is known: its sub-map is anchored and the frame was tracked or started a
  /// sub-map (a frame lost for want of depth keeps a guess).
  bool pose_known(const FrameRecord& record) const { return atlas_.pose_known(record); }
  /// Frames with a known pose over all frames (0 for none).
  double tracked_fraction() const { return atlas_.tracked_fraction(); }
  /// T_world_camera of the frames whose pose is known, at their sub-maps' current poses.
  std::vector<io::StampedPose> trajectory() const { return atlas_.trajectory(); }
  const std::vector<RelocalisationEvent>& relocalisations() const { return atlas_.relocalisations(); }
  /// Verified relocalisations refused as jumps the camera could not have made while lost, with why.
  const std::vector<std::pair<RelocalisationEvent, std::string>>& refused_relocalisations() const {
    return atlas_.refused_relocalisations();
  }
  /// Every candidate that the learned descriptors of closed unanchored sub-maps found (submap: the
  /// unanchored one; candidate: an anchored one), accepted or not.
  const std::vector<LoopCandidate>& relocalisation_candidates() const { return relocaliser_.candidates(); }
  /// finish() kept a segment that was never anchored, being larger than the map it lost (the world frame
  /// is then that segment's first keyframe, and the first part's frames have no known pose).
  bool largest_map_kept() const { return largest_map_kept_; }
  /// The anchored sub-maps resampled into one TSDF in the world frame (global fusion); an unanchored one's
  /// pose is a guess, so it stays out.
  map::TsdfVolume fuse_global() const;
  /// fuse_global at the end of a run, freeing each sub-map's volume once it is fused: memory peaks near the
  /// larger of the sub-maps and the fused map instead of their sum. Call after finish() (the back-end reads
  /// the volumes until then); afterwards the system holds no volumes, and process(), fuse_global() and this
  /// must not be called again (asserted). Poses, frames and keyframes stay.
  map::TsdfVolume release_into_global();
  /// Bytes held in memory by the sub-maps' volumes and keyframe images, resident and compact (only the
  /// keyframes' after release_into_global).
  std::size_t map_memory_bytes() const { return atlas_.memory_bytes(); }
  /// Where the sub-maps' volumes are (MapMemoryConfig).
  MapMemoryReport map_memory_report() const { return map_memory_.report(atlas_.storage()); }

 private:
  /// The first frame of a run with mappable depth starts the map; before it, frames have no sub-map.
  void start_map(const RgbdFrame& frame, FrameRecord& record);
  /// Puts a tracked frame into the active sub-map, or starts a new one (keyframe threshold or loss).
  void place(const RgbdFrame& frame, const Pose& T_world_camera, FrameRecord& record);
  void start_submap(const RgbdFrame& frame, const Pose& T_world_camera, bool lost);
  void integrate(const RgbdFrame& frame, const Pose& T_submap_camera, FrameRecord& record);
  /// Applies a relocalisation: the unanchored segment moves into the map, the back-end gets its closed
  /// sub-maps and the relocalisation constraint.
  void anchor(const SegmentAnchor& a);
  std::string implausible_jump(std::size_t target, const Pose& T_target_active) const;
  /// Hands map_memory_ the sub-maps to keep resident (the active one, the model's and the recent closed
  /// ones) when that set has changed since it last took it, or when the process is over the memory budget
  /// while a compact sub-map could go to disk.
  void manage_map_memory();

  PipelineConfig config_;
  PinholeCamera camera_;
  // Declared in the order they may be destroyed in reverse: the back-end's worker and the relocaliser's
  // task, which read the atlas's closed volumes (some spilled by map_memory_), stop first.
  Atlas atlas_;
  MapMemory map_memory_;
  std::pair<std::size_t, std::size_t> map_memory_seen_{0, 0};  ///< (sub-maps, model sub-map) last handed over
  Frontend frontend_;
  Localiser localiser_;
  std::shared_ptr<const AlignmentVerifier> verifier_;
  std::shared_ptr<PlaceDatabase> places_;  ///< with the back-end and place recognition
  Relocaliser relocaliser_;
  LoopCloser loop_closer_;
  BackendLink backend_;
  bool largest_map_kept_ = false;
  bool finished_ = false;  ///< finish() ran: no back-end job reads the volumes any more
};

}  // namespace fdslam::pipeline
