#include "fdslam/pipeline/frontend.hpp"

#include "fdslam/core/se3.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/pipeline/feature_guess.hpp"
#include "fdslam/registration/orb_method.hpp"

namespace fdslam::pipeline {

Frontend::Frontend(const PipelineConfig& config, const PinholeCamera& camera)
    : config_(config),
      camera_(camera),
      model_camera_(camera.scaled(1.0 / config.model_downscale)),
      tracker_(config.tracker) {}

void Frontend::begin_frame(const RgbdFrame& frame, FrameRecord& record) {
  const Stopwatch stage;
  // Geometry-only tracking needs no intensity pyramid.
  const cv::Mat colour = config_.tracker.photometric_weight > 0.0 ? frame.colour : cv::Mat();
  pyramid_ = odometry::build_pyramid(frame.depth, colour, camera_, config_.tracker.levels,
                                     cv::Size(model_camera_.width, model_camera_.height));
  record.timing.pyramid = stage.elapsed_ms();
}

Pose Frontend::track(const RgbdFrame& frame, const Atlas& atlas, FrameRecord& record) {
  const Pose T_world_guess = atlas.predict_T_world_camera();
  Stopwatch stage;
  Pose T_world_model = this->T_world_model(atlas);
  odometry::TrackingResult result = track_model(T_world_model.inverse() * T_world_guess);
  if (needs_feature_check(result, T_world_guess, T_world_model, atlas))
    check_with_features(frame, atlas, T_world_guess, result, T_world_model, record);
  record.timing.tracking = stage.elapsed_ms();
  keep_figures(result, record);
  if (!result.ok()) {
    record.lost = true;
    record.lost_reason = result.reason;
    return T_world_guess;
  }
  return compose(T_world_model, result.T_model_camera);  // Eq. (1)
}

bool Frontend::needs_feature_check(const odometry::TrackingResult& result, const Pose& T_world_guess,
                                   const Pose& T_world_model, const Atlas& atlas) const {
  const FeatureGuessConfig& c = config_.recovery;
  if (!c.enabled || result.reason == odometry::LostReason::NoDepth) return false;
  if (!result.ok()) return true;
  const Pose step = atlas.T_world_camera(atlas.frames().back()).inverse() * T_world_guess;
  const Pose correction = T_world_guess.inverse() * T_world_model * result.T_model_camera;
  return !within(step, c.check_translation, c.check_rotation_deg) ||
         !within(correction, c.check_translation, c.check_rotation_deg);
}

/// The feature pose confirms the dense result, or tracking is redone from it (with the model ray-cast
/// there) and the better of the two results kept. Without a feature pose, or when neither result is good,
/// the wider coarse search may still find the frame. `T_world_model` follows the model the kept result used.
void Frontend::check_with_features(const RgbdFrame& frame, const Atlas& atlas, const Pose& T_world_guess,
                                   odometry::TrackingResult& result, Pose& T_world_model,
                                   FrameRecord& record) {
  const FeatureGuessConfig& c = config_.recovery;
  record.feature_checked = true;
  const FeatureCheck features = c.use_features ? feature_pose(frame, atlas) : FeatureCheck{};
  const std::optional<Pose>& T_world_feature = features.T_world_camera;
  if (T_world_feature) {
    // A dense result the features contradict is redone even when most pixels are on the model: along a
    // wall the geometry leaves a direction free, and the tracker slides with a good overlap.
    if (result.ok() && within(T_world_feature->inverse() * T_world_model * result.T_model_camera,
                              c.agree_translation, c.agree_rotation_deg))
      return;
    const std::size_t submap = model_submap_;
    const Pose T_submap_model = T_submap_model_;
    raycast_model(atlas, submap, *T_world_feature);
    const odometry::TrackingResult retry = track_model(Pose::Identity());
    if (retry.ok() && (!result.ok() || retry.inlier_fraction > result.inlier_fraction)) {
      result = retry;
      T_world_model = *T_world_feature;
      record.feature_guess = true;
      return;
    }
    if (result.ok()) {
      model_submap_ = submap;  // the kept result's model (the buffer is ray-cast anew after the frame)
      T_submap_model_ = T_submap_model;
      return;
    }
  }
  if (config_.wide_search.enabled) search_wider(atlas, T_world_guess, result, T_world_model, record);
  // A result that features able to confirm it did not confirm must overlap the model well (a kidnapped
  // camera locks onto a wall). Frames with too few keypoints say nothing either way (a textureless scene).
  if (!T_world_feature && features.informative && result.ok() &&
      result.inlier_fraction < c.unconfirmed_min_fraction) {
    result.state = odometry::TrackingState::Lost;
    result.reason = odometry::LostReason::Unconfirmed;
  }
}

void Frontend::search_wider(const Atlas& atlas, const Pose& T_world_guess, odometry::TrackingResult& result,
                            Pose& T_world_model, FrameRecord& record) const {
  const Pose T_world_buffer = this->T_world_model(atlas);  // where model_ is ray-cast now
  const odometry::TrackingResult wide = tracker_.track_wide(
      prepared_model(), pyramid_, T_world_buffer.inverse() * T_world_guess, config_.wide_search);
  if (wide.ok() && (!result.ok() || wide.inlier_fraction > result.inlier_fraction)) {
    result = wide;
    T_world_model = T_world_buffer;
    record.wide_search = true;
  }
}

Frontend::FeatureCheck Frontend::feature_pose(const RgbdFrame& frame, const Atlas& atlas) {
  if (!have_previous_ || frame.colour.empty() || previous_colour_.empty()) return {};
  if (!previous_keypoints_) previous_keypoints_ = orb_of(previous_colour_, previous_depth_);
  if (!current_keypoints_) current_keypoints_ = orb_of(frame.colour, frame.depth);
  FeatureCheck check;
  const std::size_t enough = config_.recovery.informative_keypoints;
  check.informative = previous_keypoints_->size() >= enough && current_keypoints_->size() >= enough;
  if (const std::optional<Pose> T_last_camera =
          feature_guess(*previous_keypoints_, *current_keypoints_, config_.recovery))
    check.T_world_camera = atlas.T_world_camera(atlas.frames()[previous_]) * *T_last_camera;
  return check;
}

registration::Keypoints3d Frontend::orb_of(const cv::Mat& colour, const cv::Mat& depth) const {
  return registration::OrbMethod(config_.backend.orb).describe({colour, depth, camera_});
}

const registration::Keypoints3d& Frontend::current_keypoints(const RgbdFrame& frame) {
  if (!current_keypoints_) current_keypoints_ = orb_of(frame.colour, frame.depth);
  return *current_keypoints_;
}

std::optional<Frontend::TrackedView> Frontend::last_tracked_view(const Atlas& atlas) const {
  if (!have_previous_) return std::nullopt;
  const FrameRecord& previous = atlas.frames()[previous_];
  if (previous.lost || !atlas.submap(std::size_t(previous.submap)).anchored) return std::nullopt;
  // The failed check of the lost frame has described it already.
  return TrackedView{previous_keypoints_ ? *previous_keypoints_ : orb_of(previous_colour_, previous_depth_),
                     std::size_t(previous.submap), previous.T_submap_camera};
}

void Frontend::end_frame(const RgbdFrame& frame, const Atlas& atlas) {
  if (config_.recovery.enabled && atlas.frames().back().lost_reason != odometry::LostReason::NoDepth) {
    frame.colour.copyTo(previous_colour_);
    frame.depth.copyTo(previous_depth_);
    previous_ = atlas.frames().size() - 1;
    have_previous_ = true;
    previous_keypoints_ = std::move(current_keypoints_);  // this frame's, when the check computed them
  }
  current_keypoints_.reset();
}

void Frontend::refresh_model(const Atlas& atlas, const Pose& T_world_camera, const cv::Mat& depth,
                             FrameRecord& record) {
  const Stopwatch stage;
  const std::size_t active = atlas.active_index();
  const std::size_t preferred = preferred_model_submap(atlas);
  if (model_reusable(atlas, preferred, T_world_camera)) {
    ++model_uses_;
  } else {  // during a hand-over the previous sub-map's model, and the active one's where it falls short
    raycast_model(atlas, preferred, T_world_camera);
    record.model_raycasts = 1;
    if (preferred != active && !model_covers(depth)) {
      raycast_model(atlas, active, T_world_camera);
      record.model_raycasts = 2;
    }
    model_uses_ = 1;
  }
  record.timing.raycast = stage.elapsed_ms();
}

std::size_t Frontend::preferred_model_submap(const Atlas& atlas) const {
  const std::size_t active = atlas.active_index();
  const Submap& s = atlas.active();
  const bool handing_over =
      active > 0 && !s.started_lost &&
      s.last_frame - s.first_frame < static_cast<std::size_t>(config_.submaps.handover_frames);
  return handing_over ? active - 1 : active;
}

bool Frontend::model_covers(const cv::Mat& depth) const {
  const double scale = 1.0 / (config_.model_downscale * config_.model_downscale);
  const double frame_pixels = static_cast<double>(count_valid_depth(depth)) * scale;
  return static_cast<double>(model_.num_valid()) >= config_.submaps.handover_min_coverage * frame_pixels;
}

bool Frontend::model_reusable(const Atlas& atlas, std::size_t submap, const Pose& T_world_camera) const {
  const ModelRefreshConfig& c = config_.model_refresh;
  if (model_uses_ < 1 || model_uses_ >= c.max_frames || model_submap_ != submap) return false;
  return within(T_world_model(atlas).inverse() * T_world_camera, c.max_translation, c.max_rotation_deg);
}

const odometry::PreparedModel& Frontend::prepared_model() const {
  if (prepared_model_.empty()) prepared_model_ = tracker_.prepare(model_);
  return prepared_model_;
}

odometry::TrackingResult Frontend::track_model(const Pose& T_model_guess) const {
  return tracker_.track(prepared_model(), pyramid_, T_model_guess);
}

void Frontend::raycast_model(const Atlas& atlas, std::size_t submap, const Pose& T_world_camera) {
  model_uses_ = 0;
  prepared_model_ = {};  // before the ray-cast writes into the buffers it shares
  model_submap_ = submap;
  T_submap_model_ = atlas.submap(submap).T_world_submap.inverse() * T_world_camera;
  atlas.submap(submap).volume->pin()->raycast(model_camera_, T_submap_model_, model_);
}

Pose Frontend::T_world_model(const Atlas& atlas) const {
  return atlas.submap(model_submap_).T_world_submap * T_submap_model_;
}

}  // namespace fdslam::pipeline
