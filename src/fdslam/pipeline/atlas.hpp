#pragma once
// The atlas: the sub-maps of a run, the frames tracked in them, and which of them share a world frame.
//
// Sub-maps come in segments: a segment is the run of sub-maps from one tracking loss to the next (the
// first starts the map). The sub-maps of a segment are linked by odometry and move together. A segment
// started by a loss is unanchored, its pose relative to the map unknown (a guess), until a relocalisation
// or a loop anchors it as a whole. A frame's world pose is known only through an anchored sub-map:
//
//   T_world_camera = T_world_submap * T_submap_camera.                                              (1)
//
// The atlas is the only owner of anchoring state (Submap::anchored, Submap::started_lost, the unanchored
// segment): the other stages read it and ask the atlas to change it.
//
// Thread-safety: not thread-safe; one thread (the caller of System::process) reads and writes it. Other
// threads get the closed sub-maps' volume handles (volumes()), never the atlas.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/pipeline/frame_record.hpp"
#include "fdslam/pipeline/map_archive.hpp"
#include "fdslam/pipeline/map_memory.hpp"
#include "fdslam/pipeline/place_recognition.hpp"
#include "fdslam/pipeline/submap.hpp"

namespace fdslam::pipeline {

/// An unanchored sub-map put into the map frame by relocalising one of its frames (or its keyframe).
struct RelocalisationEvent {
  std::size_t frame = 0;  ///< data-set index of the relocalised frame
  int submap = 0;         ///< the unanchored (active) sub-map
  int target = 0;         ///< the anchored sub-map it was relocalised against
  std::size_t feature_inliers = 0;
  double inlier_fraction = 0.0;
  Pose T_target_submap = Pose::Identity();
  AlignmentScores scores;  ///< the verification's second look (By::Loop: the loop candidate's)
  /// Frame: a frame relocalised by ORB while tracking; Descriptors: a closed unanchored sub-map by the
  /// learned descriptors while tracking goes on; Loop: at the end of the run, a loop the back-end accepted
  /// between the sub-map and an anchored one (its pose is then the bundle adjustment's).
  enum class By { Frame, Descriptors, Loop } by = By::Frame;
};
/// "frame", "descriptors", "loop" (stats.json `relocalisations[].by`).
std::string to_string(RelocalisationEvent::By by);

/// Sub-maps [first, end) that share one anchoring: from the loss that started them to the next loss.
struct Segment {
  std::size_t first = 0, end = 0;
};

class Atlas {
 public:
  /// `tsdf`: the new sub-maps' volume settings.
  explicit Atlas(const map::TsdfConfig& tsdf) : tsdf_(tsdf) {}

  /// The map's anchored sub-maps with a volume become closed, anchored sub-maps (renumbered 0, 1, ...;
  /// see System::adopt_map), and new sub-maps take the map's voxel size, truncation and weight cap. Call
  /// before the first sub-map. Returns the number adopted (0: the map had none).
  std::size_t adopt(MapArchive map);
  /// Sub-maps adopted from a saved map (the first ones); 0 without adopt().
  std::size_t loaded_submaps() const { return loaded_submaps_; }
  /// The new sub-maps' volume settings (a loaded map's geometry after adopt()).
  const map::TsdfConfig& tsdf() const { return tsdf_; }

  const std::vector<Submap>& submaps() const { return submaps_; }
  const Submap& submap(std::size_t i) const { return submaps_[i]; }
  /// No sub-map of this run has started yet (loaded ones may be there).
  bool started() const { return submaps_.size() > loaded_submaps_; }
  std::size_t active_index() const { return submaps_.size() - 1; }
  const Submap& active() const { return submaps_.back(); }

  /// Starts a sub-map at T_world_camera (m) whose keyframe is `frame`; the active one is closed. After a
  /// loss (`lost`) the new sub-map starts an unanchored segment (the first sub-map of a run without a
  /// loaded map is anchored: it defines the world frame); otherwise it shares the closed one's anchoring.
  void start_submap(const RgbdFrame& frame, const Pose& T_world_camera, bool lost);
  /// Integrates the frame (depth in m, `colour` in the model's exposure) into the active sub-map at
  /// T_submap_camera (m).
  void integrate(const RgbdFrame& frame, const cv::Mat& colour, const PinholeCamera& camera,
                 const Pose& T_submap_camera);
  /// The active sub-map's frame range ends at `frame_index` (after its model is ray-cast: the hand-over
  /// counts the frames integrated before the current one).
  void extend_active(std::size_t frame_index) { submaps_.back().last_frame = frame_index; }

  /// The segment of sub-map i.
  Segment segment_of(std::size_t i) const;
  /// First sub-map of the segment the active sub-map belongs to, when it is unanchored (the last segment
  /// started by a loss otherwise).
  std::size_t unanchored_segment_start() const { return segment_start_; }
  /// Moves the active unanchored segment rigidly so that the active sub-map sits at
  /// T_world_target * T_target_active, and anchors it.
  void anchor_segment(std::size_t target, const Pose& T_target_active);
  /// After the final bundle adjustment: an unanchored segment that an accepted loop ties to an anchored
  /// sub-map is anchored at the back-end's poses. Returns one event per segment anchored so.
  std::vector<RelocalisationEvent> anchor_by_loops(const std::vector<LoopCandidate>& loops);
  /// The map is the anchored sub-maps; a segment that never joined them but holds more frames with a pose
  /// replaces them (ORB-SLAM3 saves its biggest map for the same reason), the world frame moving to its
  /// first keyframe. A loaded map stays the map. Returns whether a segment replaced it.
  bool keep_the_largest_map();

  /// The back-end's optimised poses T_world_submap for sub-maps [0, poses.size()); later ones (not yet
  /// optimised) move rigidly with the newest optimised one, so the active sub-map stays consistent with
  /// the frames tracked in it.
  void apply_optimised_poses(const std::vector<Pose>& poses);

  /// Frames, in the order processed; a frame's pose is Eq. (1) at its sub-map's current pose.
  void add_frame(const FrameRecord& record) { frames_.push_back(record); }
  const std::vector<FrameRecord>& frames() const { return frames_; }
  /// Eq. (1); identity for a frame before the map started.
  Pose T_world_camera(const FrameRecord& record) const;
  /// The frame's world pose is known: its sub-map is anchored and the frame was tracked or started a
  /// sub-map (a frame lost for want of depth keeps a guess).
  bool pose_known(const FrameRecord& record) const;
  /// The constant-velocity guess of the next frame's T_world_camera, from the last two frames.
  Pose predict_T_world_camera() const;
  /// Frames with a known pose over all frames (0 for none).
  double tracked_fraction() const;
  std::size_t lost_frames() const;
  /// T_world_camera of the frames whose pose is known.
  std::vector<io::StampedPose> trajectory() const;

  /// The anchoring history: every relocalisation (of frames and sub-maps), in order.
  void add_relocalisation(const RelocalisationEvent& event) { relocalisations_.push_back(event); }
  /// A relocalisation that was verified but refused (the segment could not have moved that far).
  void add_refused_relocalisation(const RelocalisationEvent& event, std::string why) {
    refused_.emplace_back(event, std::move(why));
  }
  const std::vector<std::pair<RelocalisationEvent, std::string>>& refused_relocalisations() const {
    return refused_;
  }
  /// Seconds the camera moved unobserved since the last frame tracked in an anchored sub-map: the time
  /// between consecutive frames where either is lost (tracked frames of unanchored sub-maps in between
  /// measured their motion); infinity when no such frame is there.
  double lost_interval_s() const;
  /// Seconds the camera was unobserved across the link from sub-map i-1 to i when that link is a guess, or
  /// 0 when it is measured: i started lost (Submap::unobserved_s; > 0 always) and its segment or the one
  /// before it is not anchored. Once both segments are anchored their relative pose is the map's; until
  /// then it is where the lost camera was guessed to be, even when one of the two has been anchored since.
  double guessed_link_s(std::size_t i) const;
  const std::vector<RelocalisationEvent>& relocalisations() const { return relocalisations_; }
  /// A frame was relocalised against the loaded map, or a sub-map of this run joined it.
  bool found_loaded_map() const;

  /// Volume handles of sub-maps [0, end), for readers on other threads (closed sub-maps only).
  VolumeHandles volumes(std::size_t end) const;
  /// Keyframes of sub-maps [0, end) (their images are shared, never modified).
  std::vector<Keyframe> keyframes(std::size_t end) const;
  /// The anchored sub-maps resampled into one TSDF in the world frame (global fusion).
  map::TsdfVolume fuse_global() const;
  /// fuse_global, freeing each sub-map's volume once fused (fuse_and_release).
  map::TsdfVolume release_into_global();
  /// release_into_global() ran: the volumes are gone.
  bool released() const { return !submaps_.empty() && !submaps_.front().volume; }
  /// What map memory moves, by sub-map.
  std::vector<SubmapStorage> storage() const;
  /// Bytes held in memory by the sub-maps' volumes and keyframe images, resident and compact.
  std::size_t memory_bytes() const;

 private:
  map::TsdfConfig tsdf_;
  std::vector<Submap> submaps_;
  std::vector<FrameRecord> frames_;
  std::vector<RelocalisationEvent> relocalisations_;
  std::vector<std::pair<RelocalisationEvent, std::string>> refused_;
  std::size_t loaded_submaps_ = 0;  ///< adopt()'s sub-maps, submaps_[0, loaded_submaps_)
  std::size_t segment_start_ = 0;   ///< first sub-map of the last segment a loss started
};

}  // namespace fdslam::pipeline
