#pragma once
// The front-end: a frame in, its tracking result out.
//
// Each frame's pyramid is built at the model's resolution and tracked frame-to-model against the model,
// a ray-cast of one sub-map, from the constant-velocity guess. A fast or failed frame is checked against
// an ORB + RANSAC pose from the previous frame (FeatureGuessConfig) and retried from it, and optionally
// after a wider search of the coarsest level (WideSearchConfig). After the frame's integration the model
// is ray-cast again at the frame's pose, unless the one rendered may serve the next frame too
// (ModelRefreshConfig). For the first frames of a sub-map (the hand-over, SubmapConfig) the model is the
// previous sub-map's while it covers the frame.
//
// The model is ray-cast at T_submap_model in sub-map model_submap(), so
//
//   T_world_camera = T_world_submap * T_submap_model * T_model_camera,                              (1)
//
// T_model_camera being the tracker's estimate.
//
// Thread-safety: not thread-safe; the caller of System::process uses it. It reads the atlas (sub-map
// volumes and poses, the frames tracked so far), which it is handed for each call, and never writes it.
#include <cstddef>
#include <optional>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/core/surface_image.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/odometry/tracker.hpp"
#include "fdslam/pipeline/atlas.hpp"
#include "fdslam/pipeline/config.hpp"
#include "fdslam/pipeline/frame_record.hpp"
#include "fdslam/registration/keypoints.hpp"

namespace fdslam::pipeline {

class Frontend {
 public:
  /// `camera`: the input frames' camera (validated by the caller); the model's is camera scaled by
  /// 1 / config.model_downscale.
  Frontend(const PipelineConfig& config, const PinholeCamera& camera);

  const PinholeCamera& model_camera() const { return model_camera_; }
  const odometry::Tracker& tracker() const { return tracker_; }

  /// Builds the frame's pyramid (every frame's: tracking and relocalisation use it); times it in `record`.
  void begin_frame(const RgbdFrame& frame, FrameRecord& record);
  /// The current frame's pyramid (begin_frame).
  const odometry::FramePyramid& pyramid() const { return pyramid_; }
  /// Tracks the frame against the model from the constant-velocity guess, with the feature check and the
  /// wide search where they apply; the kept result's figures go into `record`. Returns the frame's
  /// T_world_camera, Eq. (1), or the guess when tracking is lost (record.lost and lost_reason set).
  Pose track(const RgbdFrame& frame, const Atlas& atlas, FrameRecord& record);
  /// After the frame's integration into the active sub-map at T_world_camera: ray-casts the model for the
  /// next frame (during a hand-over the previous sub-map's, and the active one's where that falls short of
  /// the frame's `depth`), unless the one rendered is still recent (ModelRefreshConfig). Sets
  /// record.model_raycasts and times it.
  void refresh_model(const Atlas& atlas, const Pose& T_world_camera, const cv::Mat& depth,
                     FrameRecord& record);
  /// The frame is done (its record is the atlas's last): a frame with depth becomes the previous frame of
  /// the next feature check.
  void end_frame(const RgbdFrame& frame, const Atlas& atlas);

  /// ORB keypoints of the current frame, computed once per frame (the feature check's, or relocalisation's).
  const registration::Keypoints3d& current_keypoints(const RgbdFrame& frame);
  /// The previous frame with depth, when it was tracked into an anchored sub-map: its ORB, its sub-map and
  /// its pose there (what a segment that starts with the current frame's loss can be relocalised against).
  struct TrackedView {
    registration::Keypoints3d orb;
    std::size_t submap = 0;
    Pose T_submap_camera = Pose::Identity();
  };
  std::optional<TrackedView> last_tracked_view(const Atlas& atlas) const;

  /// The model and its ray-casts (the localiser uses them too).
  /// Tracks the current frame's pyramid against the model from T_model_guess (the guess in the model's
  /// camera frame: T_world_model(atlas)^-1 T_world_guess).
  odometry::TrackingResult track_model(const Pose& T_model_guess) const;
  /// Ray-casts sub-map `submap`'s volume at T_world_camera (m) into the model.
  void raycast_model(const Atlas& atlas, std::size_t submap, const Pose& T_world_camera);
  /// The model holds SubmapConfig::handover_min_coverage of the frame's valid depth pixels (at the model's
  /// resolution).
  bool model_covers(const cv::Mat& depth) const;
  std::size_t model_valid_pixels() const { return model_.num_valid(); }
  /// The sub-map the model is ray-cast from, and its pose there.
  std::size_t model_submap() const { return model_submap_; }
  const Pose& T_submap_model() const { return T_submap_model_; }
  Pose T_world_model(const Atlas& atlas) const;

 private:
  struct FeatureCheck {
    std::optional<Pose> T_world_camera;  ///< the feature pose, when RANSAC found one
    bool informative = false;            ///< both frames have enough keypoints to confirm or contradict
  };
  /// T_world_camera of the frame from ORB + RANSAC against the previous frame with depth, if found. A
  /// lost previous frame started a sub-map at its guessed pose: the feature pose then tracks inside it.
  FeatureCheck feature_pose(const RgbdFrame& frame, const Atlas& atlas);
  bool needs_feature_check(const odometry::TrackingResult& result, const Pose& T_world_guess,
                           const Pose& T_world_model, const Atlas& atlas) const;
  void check_with_features(const RgbdFrame& frame, const Atlas& atlas, const Pose& T_world_guess,
                           odometry::TrackingResult& result, Pose& T_world_model, FrameRecord& record);
  /// The wider coarse search (WideSearchConfig) from the motion guess against the model as it is ray-cast;
  /// its result replaces `result` when it is good and matches more of the frame.
  void search_wider(const Atlas& atlas, const Pose& T_world_guess, odometry::TrackingResult& result,
                    Pose& T_world_model, FrameRecord& record) const;
  registration::Keypoints3d orb_of(const cv::Mat& colour, const cv::Mat& depth) const;
  /// The sub-map to track against: the previous one during a hand-over, else the active one.
  std::size_t preferred_model_submap(const Atlas& atlas) const;
  bool model_reusable(const Atlas& atlas, std::size_t submap, const Pose& T_world_camera) const;
  const odometry::PreparedModel& prepared_model() const;

  PipelineConfig config_;
  PinholeCamera camera_, model_camera_;
  odometry::Tracker tracker_;
  odometry::FramePyramid pyramid_;  ///< the current frame's (begin_frame)

  SurfaceImage model_;  ///< ray-cast of sub-map model_submap_ at T_submap_model_
  /// model_ prepared for tracker_ (its pyramid and gradients), built when first tracked against and dropped
  /// by raycast_model: the frames that reuse a ray-cast reuse it too.
  mutable odometry::PreparedModel prepared_model_;
  std::size_t model_submap_ = 0;
  Pose T_submap_model_ = Pose::Identity();
  /// Frames tracked against model_ since refresh_model rendered it (0: it is not that render any more,
  /// e.g. a check ray-cast another pose into the buffer).
  int model_uses_ = 0;

  /// The previous frame with depth: its images (copied into reused buffers) and its index in the atlas.
  cv::Mat previous_colour_, previous_depth_;
  /// ORB keypoints of the previous frame (computed when first needed) and of the current frame.
  std::optional<registration::Keypoints3d> previous_keypoints_, current_keypoints_;
  std::size_t previous_ = 0;
  bool have_previous_ = false;
};

}  // namespace fdslam::pipeline
