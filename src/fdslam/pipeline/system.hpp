#pragma once
// The SLAM system: wires odometry and sub-maps frame by frame.
//
// Per frame: build the frame pyramid at the model's resolution, track it against the ray-cast of the active
// sub-map (frame-to-model), integrate it into that sub-map, ray-cast the model for the next frame. A new
// sub-map (with its keyframe) starts when the camera moves or turns past a threshold from the sub-map's
// keyframe, or when tracking is lost. Frames store T_submap_camera, so moving a sub-map moves its frames.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "fdslam/backend/sparse_backend.hpp"
#include "fdslam/core/camera.hpp"
#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/core/surface_image.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/odometry/tracker.hpp"
#include "fdslam/pipeline/feature_guess.hpp"
#include "fdslam/pipeline/loop_alignment.hpp"
#include "fdslam/pipeline/map_archive.hpp"
#include "fdslam/pipeline/map_memory.hpp"
#include "fdslam/pipeline/place_recognition.hpp"
#include "fdslam/pipeline/relocalisation.hpp"
#include "fdslam/pipeline/submap.hpp"

namespace fdslam::pipeline {

struct SubmapConfig {
  double max_translation = 1.0;    ///< m from the keyframe before a new sub-map starts
  double max_rotation_deg = 60.0;  ///< degrees from the keyframe before a new sub-map starts
  /// Hand-over: for this many frames after a sub-map starts (from a keyframe, not after a loss), tracking
  /// still uses the previous sub-map's model, while the frames already go into the new one. A fresh sub-map's
  /// model is a single frame; tracking against it at once costs accuracy at every switch
  /// (docs/defaults.md).
  int handover_frames = 20;
  /// During the hand-over the previous sub-map's model is used only while it covers at least this fraction
  /// of the frame's valid depth pixels; otherwise (the camera has turned away from it, as in fast rotations)
  /// the new sub-map's own model is ray-cast instead.
  double handover_min_coverage = 0.7;
};

/// When the model is ray-cast again. After each frame's integration the model is ray-cast at the frame's
/// pose, unless the one already rendered is recent: it has served fewer than max_frames frames, is of the
/// same sub-map, was rendered within max_translation and max_rotation_deg of the camera, and no check has
/// ray-cast another pose into the buffer since. The next frame is then tracked against that model, which
/// lacks the newest frames' fusion. 1 = after every frame, as KinectFusion does. The defaults save about
/// two ray-casts in three on a slow camera at no cost in ATE (docs/rendering.md).
struct ModelRefreshConfig {
  int max_frames = 3;             ///< frames one ray-cast may serve (1: ray-cast after every frame)
  double max_translation = 0.05;  ///< m between the model's pose and the camera, at most
  double max_rotation_deg = 3.0;  ///< degrees between the model's pose and the camera, at most
};

struct PipelineConfig {
  map::TsdfConfig tsdf;
  odometry::TrackerConfig tracker;
  SubmapConfig submaps;
  /// Sparse feature map + bundle adjustment over sub-map poses in a background thread.
  bool use_backend = true;
  backend::SparseBackendConfig backend;
  /// Dense loop constraints from each closed keyframe to the older sub-maps near it (with the back-end).
  LoopAlignmentConfig loops;
  /// Loops found by the learned descriptors among all older sub-maps (with the back-end).
  PlaceRecognitionConfig place_recognition;
  /// A frame the dense tracker loses is retried from an ORB + RANSAC pose against the previous frame.
  FeatureGuessConfig recovery;
  /// A checked frame (FeatureGuessConfig) that the features do not confirm is also tracked after a wider
  /// search of the coarsest pyramid level around the motion guess.
  odometry::WideSearchConfig wide_search;
  /// A sub-map started after a loss is unanchored until a frame in it is relocalised against an older one.
  RelocalisationConfig relocalisation;
  /// The model is ray-cast and tracked at the input size divided by this (1, 2 or 4). 2 (320x240 for
  /// 640x480 input) keeps tracking accurate to well under a voxel and costs a quarter of the ray-cast.
  int model_downscale = 2;
  ModelRefreshConfig model_refresh;
  /// Track in a loaded map (System::adopt_map) without changing it: no integration, no new sub-maps, no
  /// back-end. Each frame is tracked against the ray-cast of one loaded sub-map; a frame that tracking
  /// loses (and the first) is relocalised against the map's keyframes, and has no pose when that fails.
  bool localise_only = false;
  /// Closed sub-maps kept compact while unread, and spilled to disk past a memory budget.
  MapMemoryConfig map_memory;

  /// Throws InputError for values that cannot work.
  void validate() const;
};

/// Milliseconds spent on each stage of one frame.
struct FrameTiming {
  double pyramid = 0.0, tracking = 0.0, integration = 0.0, raycast = 0.0, total = 0.0;
};

/// What the system knows about one processed frame.
struct FrameRecord {
  std::size_t index = 0;
  double timestamp = 0.0;
  int submap = 0;  ///< id of the sub-map the frame belongs to; -1 before the first frame with depth
  Pose T_submap_camera = Pose::Identity();
  bool lost = false;  ///< tracking failed on this frame (its pose is a constant-velocity guess)
  odometry::LostReason lost_reason = odometry::LostReason::None;
  std::size_t inliers = 0;           ///< of the kept tracking result (TrackingResult)
  double inlier_fraction = 0.0;      ///< of the kept tracking result
  double overlap_agreement = 0.0;    ///< of the kept tracking result
  bool widened_normal_gate = false;  ///< of the kept tracking result (TrackingResult)
  double photometric_gain = 1.0;     ///< of the kept tracking result (TrackerConfig::photometric_affine)
  int iterations = 0;                ///< Gauss-Newton iterations of the kept tracking result, all levels
  bool feature_checked = false;      ///< compared with an ORB + RANSAC pose (see FeatureGuessConfig)
  bool feature_guess = false;  ///< tracked on a retry from the ORB + RANSAC pose (the motion guess failed)
  bool wide_search = false;    ///< tracked after the wider coarse search (WideSearchConfig)
  /// Ray-casts of the model after this frame's integration: 0 (the one before serves the next frame too,
  /// ModelRefreshConfig), 1, or 2 in a hand-over (the previous sub-map's, then the active one's where the
  /// previous one did not cover the frame).
  int model_raycasts = 0;
  FrameTiming timing;
};

/// An unanchored sub-map put into the map frame by relocalising one of its frames (or its keyframe).
struct RelocalisationEvent {
  std::size_t frame = 0;  ///< data-set index of the relocalised frame
  int submap = 0;         ///< the unanchored (active) sub-map
  int target = 0;         ///< the anchored sub-map it was relocalised against
  std::size_t feature_inliers = 0;
  double inlier_fraction = 0.0;
  Pose T_target_submap = Pose::Identity();
  /// Frame: a frame relocalised by ORB while tracking; Descriptors: a closed unanchored sub-map by the
  /// learned descriptors while tracking goes on; Loop: at the end of the run, a loop the back-end accepted
  /// between the sub-map and an anchored one (its pose is then the bundle adjustment's).
  enum class By { Frame, Descriptors, Loop } by = By::Frame;
};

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
  std::size_t loaded_submaps() const { return loaded_submaps_; }
  /// A frame was relocalised against the loaded map, or a sub-map of this run joined it.
  bool found_loaded_map() const;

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
  std::vector<backend::KeyframeReport> backend_reports() const;
  std::vector<std::string> backend_errors() const;
  /// Every loop candidate (dense near the pose guess, and learned), and the learned path's per-sub-map
  /// times (empty without the back-end / place recognition).
  std::vector<LoopCandidate> loop_candidates() const;
  std::vector<PlaceTiming> place_timings() const;

  const std::vector<FrameRecord>& frames() const { return frames_; }
  const std::vector<Submap>& submaps() const { return submaps_; }
  std::size_t lost_frames() const;
  Pose T_world_camera(const FrameRecord& record) const;
  /// The frame's world pose is known: its sub-map is anchored and the frame was tracked or started a
  /// sub-map (a frame lost for want of depth keeps a guess).
  bool pose_known(const FrameRecord& record) const;
  /// Frames with a known pose over all frames (0 for none).
  double tracked_fraction() const;
  /// T_world_camera of the frames whose pose is known, at their sub-maps' current poses.
  std::vector<io::StampedPose> trajectory() const;
  const std::vector<RelocalisationEvent>& relocalisations() const { return relocalisations_; }
  /// Every candidate that the learned descriptors of closed unanchored sub-maps found (submap: the
  /// unanchored one; candidate: an anchored one), accepted or not.
  const std::vector<LoopCandidate>& relocalisation_candidates() const { return reloc_candidates_; }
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
  std::size_t map_memory_bytes() const;
  /// Where the sub-maps' volumes are (MapMemoryConfig).
  MapMemoryReport map_memory_report() const;

 private:
  /// localise_only: the frame tracked against the loaded map from the motion guess, else relocalised
  /// against its keyframes; the model is then ray-cast at its pose.
  void localise(const RgbdFrame& frame, FrameRecord& record);
  /// localise_only: ray-casts the model at T_world_camera from the sub-map `current` while it covers the
  /// frame (SubmapConfig::handover_min_coverage), else from the one whose keyframe is nearest.
  void raycast_localisation_model(std::size_t current, const Pose& T_world_camera, const cv::Mat& depth);
  /// pyramid_ of the frame at the model's resolution (process() builds it for every frame).
  void build_frame_pyramid(const RgbdFrame& frame);
  /// Tracks the frame against the model; returns its T_world_camera (the constant-velocity guess when lost).
  Pose track(const RgbdFrame& frame, FrameRecord& record);
  /// T_world_camera of the frame from ORB + RANSAC against the previous frame with depth, if found. A
  /// lost previous frame started a sub-map at its guessed pose: the feature pose then tracks inside it.
  struct FeatureCheck {
    std::optional<Pose> T_world_camera;  ///< the feature pose, when RANSAC found one
    bool informative = false;            ///< both frames have enough keypoints to confirm or contradict
  };
  FeatureCheck feature_pose(const RgbdFrame& frame);
  bool needs_feature_check(const odometry::TrackingResult& result, const Pose& T_world_guess,
                           const Pose& T_world_model) const;
  void check_with_features(const RgbdFrame& frame, const odometry::FramePyramid& pyramid,
                           const Pose& T_world_guess, odometry::TrackingResult& result, Pose& T_world_model,
                           FrameRecord& record);
  /// The wider coarse search (WideSearchConfig) from the motion guess against the model as it is ray-cast;
  /// its result replaces `result` when it is good and matches more of the frame.
  void search_wider(const odometry::FramePyramid& pyramid, const Pose& T_world_guess,
                    odometry::TrackingResult& result, Pose& T_world_model, FrameRecord& record) const;
  void remember_previous(const RgbdFrame& frame);
  place::Keypoints3d orb_of(const cv::Mat& colour, const cv::Mat& depth) const;
  /// Puts a tracked frame into the active sub-map, or starts a new one (keyframe threshold or loss).
  void place(const RgbdFrame& frame, const Pose& T_world_camera, FrameRecord& record);
  void start_submap(const RgbdFrame& frame, const Pose& T_world_camera, bool lost);
  /// Submits the closed sub-maps up to `submap` in order; an unanchored one (and those after it) waits
  /// until it is anchored, unless `force` (its segment was given up, or the sequence ended).
  void submit_keyframe(std::size_t submap, bool force = false);
  /// Relocalisation targets: the keyframes of the anchored sub-maps among the first `end`.
  std::vector<RelocalisationTarget> keyframe_targets(std::size_t end);
  /// The frame (its ORB, computed once, and pyramid_) relocalised against `targets` (relocalise_frame).
  std::optional<Relocalisation> relocalise(const RgbdFrame& frame,
                                           const std::vector<RelocalisationTarget>& targets);
  /// Every few frames while the active sub-map is unanchored: relocalises the frame and anchors it.
  void try_relocalise(const RgbdFrame& frame);
  /// A sub-map of the unanchored segment closed: its learned descriptors are matched against the anchored
  /// sub-maps on another thread while tracking goes on (one task at a time; the newest sub-map that closes
  /// meanwhile goes next).
  void start_descriptor_relocalisation(std::size_t submap);
  /// Anchors the segment with the task's best accepted candidate once it is done (`wait`: blocks for it).
  void collect_descriptor_relocalisation(bool wait);
  void anchor_segment(const Relocalisation& r, const Pose& T_active_camera, std::size_t frame_index,
                      RelocalisationEvent::By by = RelocalisationEvent::By::Frame);
  /// After the final bundle adjustment: an unanchored segment that an accepted loop ties to an anchored
  /// sub-map takes the back-end's poses as known.
  void anchor_by_loops();
  /// [first, end) of the sub-maps that share sub-map i's anchoring: from the loss that started them to
  /// the next loss.
  std::pair<std::size_t, std::size_t> segment_of(std::size_t i) const;
  void keep_the_largest_map();
  const place::Keypoints3d& keyframe_orb(std::size_t submap);
  /// The back-end job's loop_constraints for closed sub-map `index` (see LoopAlignmentConfig).
  std::function<std::vector<backend::RelativePoseConstraint>(const std::vector<Pose>&)> loop_constraints_of(
      std::size_t index) const;
  void apply_backend_poses();
  Pose predict_T_world_camera() const;
  bool needs_new_submap(const Pose& T_submap_camera) const;
  void integrate_and_raycast(const RgbdFrame& frame, const Pose& T_submap_camera, FrameRecord& record);
  /// Hands map_memory_ the sub-maps to keep resident (the active one, the model's and the recent closed
  /// ones) when that set has changed since it last took it, or when the process is over the memory budget
  /// while a compact sub-map could go to disk.
  void manage_map_memory();
  std::vector<SubmapStorage> storage() const;  // what map_memory_ moves, by sub-map

  PipelineConfig config_;
  PinholeCamera camera_, model_camera_;
  odometry::Tracker tracker_;
  /// The tracker that checks loop closures and relocalisations: tracker_'s settings with the fixed normal
  /// gate, since a gate widened to what matches would also let a wrong alignment pass the check.
  odometry::Tracker verifier_;
  std::vector<Submap> submaps_;
  std::vector<FrameRecord> frames_;
  Pose T_world_model() const;
  std::size_t model_submap() const;
  void raycast_model(std::size_t submap, const Pose& T_world_camera);
  /// model_ holds SubmapConfig::handover_min_coverage of the frame's valid depth pixels (at its resolution).
  bool model_covers(const cv::Mat& depth) const;

  /// The previous frame with depth: its images (copied into reused buffers) and its index in frames_.
  cv::Mat previous_colour_, previous_depth_;
  /// ORB keypoints of the previous frame (computed when first needed) and of the current frame.
  std::optional<place::Keypoints3d> previous_keypoints_, current_keypoints_;
  std::size_t previous_ = 0;
  bool have_previous_ = false;

  std::vector<std::optional<place::Keypoints3d>> keyframe_orb_;  ///< per sub-map, computed when first needed
  std::vector<RelocalisationEvent> relocalisations_;
  /// The last frame tracked before the loss that opened the segment: ORB, sub-map and pose in it.
  std::optional<place::Keypoints3d> before_loss_orb_;
  std::size_t before_loss_submap_ = 0;
  Pose T_submap_before_loss_ = Pose::Identity();
  std::size_t segment_start_ = 0;  ///< first sub-map of the unanchored segment (while the active one is)
  int frames_unanchored_ = 0;
  /// The relocalisation constraint for the active sub-map's back-end job (from = target, to = active).
  std::optional<backend::RelativePoseConstraint> pending_reloc_;

  odometry::FramePyramid pyramid_;  ///< the current frame's (built first in process())
  SurfaceImage model_;              ///< ray-cast of sub-map model_submap_ at T_modelsubmap_model_
  /// model_ prepared for tracker_ (its pyramid and gradients), built when first tracked against and dropped
  /// by raycast_model: the frames that reuse a ray-cast reuse it too.
  mutable odometry::PreparedModel prepared_model_;
  const odometry::PreparedModel& prepared_model() const;
  std::size_t model_submap_ = 0;
  Pose T_modelsubmap_model_ = Pose::Identity();
  /// Frames tracked against model_ since integrate_and_raycast rendered it (0: it is not that render any
  /// more, e.g. a check ray-cast another pose into the buffer).
  int model_uses_ = 0;
  bool model_reusable(std::size_t submap, const Pose& T_world_camera) const;

  bool largest_map_kept_ = false;
  std::size_t loaded_submaps_ = 0;  ///< adopt_map's sub-maps, submaps_[0, loaded_submaps_)
  bool finished_ = false;           ///< finish() ran: no back-end job reads the volumes any more
  /// release_into_global() ran: the volumes are gone.
  bool released() const { return !submaps_.empty() && !submaps_.front().volume; }
  std::size_t submitted_keyframes_ = 0;
  std::uint64_t backend_version_ = 0;
  std::shared_ptr<PlaceDatabase> places_;  ///< used by the back-end's worker only (and its timings)
  std::shared_ptr<LoopLog> loop_log_;      ///< with the back-end: every loop candidate
  /// Where closed sub-maps' bytes are; destroyed after the tasks below, which read spilled volumes.
  MapMemory map_memory_;
  std::pair<std::size_t, std::size_t> map_memory_seen_{0, 0};  ///< (sub-maps, model sub-map) last handed over
  /// The running descriptor relocalisation of closed sub-map reloc_submap_ (reads closed volumes and
  /// places_; destroyed, i.e. waited for, before them).
  std::future<std::vector<LoopCandidate>> reloc_task_;
  std::size_t reloc_submap_ = 0;
  std::optional<std::size_t> reloc_next_;            ///< closed while the task ran: described next
  std::vector<LoopCandidate> reloc_candidates_;      ///< every candidate of the descriptor relocalisations
  std::unique_ptr<backend::SparseBackend> backend_;  // last: stopped before the sub-maps it reads go
};

}  // namespace fdslam::pipeline
