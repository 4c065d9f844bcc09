#include "fdslam/pipeline/system.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/odometry/motion.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/place/baselines.hpp"

namespace fdslam::pipeline {

namespace {

/// A keyframe's pyramid at the model camera's resolution, for the tracker (loop and relocalisation checks).
odometry::FramePyramid keyframe_pyramid(const Keyframe& kf, const PinholeCamera& camera,
                                        const PinholeCamera& model_camera, const odometry::Tracker& tracker) {
  const KeyframeImages::Images images = kf.images->get();
  return odometry::build_pyramid(images.depth, images.colour, camera, tracker.config().levels,
                                 cv::Size(model_camera.width, model_camera.height));
}

odometry::TrackerConfig verification_tracker(odometry::TrackerConfig c) {
  c.widen_normal_gate = false;
  return c;
}

}  // namespace

void PipelineConfig::validate() const {
  tracker.validate();
  backend.validate();  // also without the back-end: a bad value is an error where it is written
  loops.validate();
  recovery.validate();
  wide_search.validate();
  relocalisation.validate();
  place_recognition.validate();
  map_memory.validate();
  if (model_downscale != 1 && model_downscale != 2 && model_downscale != 4)
    throw InputError("pipeline.model_downscale must be 1, 2 or 4 (got " + std::to_string(model_downscale) +
                     ")");
  if (model_refresh.max_frames < 1)
    throw InputError("pipeline.model_refresh.max_frames must be >= 1 (got " +
                     std::to_string(model_refresh.max_frames) + ")");
  if (!(model_refresh.max_translation >= 0.0) || !(model_refresh.max_rotation_deg >= 0.0))
    throw InputError("pipeline.model_refresh.max_translation and max_rotation_deg must be >= 0");
  if (!(submaps.max_translation > 0.0) || !(submaps.max_rotation_deg > 0.0))
    throw InputError("submaps.max_translation and submaps.max_rotation_deg must be positive");
  if (submaps.handover_frames < 0)
    throw InputError("submaps.handover_frames must be >= 0 (got " + std::to_string(submaps.handover_frames) +
                     ")");
  if (!(submaps.handover_min_coverage >= 0.0 && submaps.handover_min_coverage <= 1.0))
    throw InputError("submaps.handover_min_coverage must be in [0, 1] (got " +
                     std::to_string(submaps.handover_min_coverage) + ")");
}

System::System(const PipelineConfig& config, const PinholeCamera& camera)
    : config_(config),
      camera_(camera),
      tracker_(config.tracker),
      verifier_(verification_tracker(config.tracker)),
      map_memory_(config.map_memory) {
  config_.validate();
  camera_.validate("input camera");
  if (camera_.width % config_.model_downscale != 0 || camera_.height % config_.model_downscale != 0)
    throw InputError("input size " + std::to_string(camera_.width) + "x" + std::to_string(camera_.height) +
                     " is not divisible by pipeline.model_downscale " +
                     std::to_string(config_.model_downscale));
  model_camera_ = camera_.scaled(1.0 / config_.model_downscale);
  if (config_.localise_only) config_.use_backend = false;  // nothing changes the loaded map
  if (config_.use_backend && config_.place_recognition.enabled)
    places_ = std::make_shared<PlaceDatabase>(config_.place_recognition);
  if (config_.use_backend) loop_log_ = std::make_shared<LoopLog>();
  if (config_.use_backend) backend_ = std::make_unique<backend::SparseBackend>(camera_, config_.backend);
}

namespace {

/// The kept tracking result's figures in the frame's record.
void keep_figures(const odometry::TrackingResult& result, FrameRecord& record) {
  record.inliers = result.inliers;
  record.inlier_fraction = result.inlier_fraction;
  record.overlap_agreement = result.overlap_agreement;
  record.widened_normal_gate = result.widened_normal_gate;
  record.photometric_gain = result.photometric_gain;
  record.iterations = result.iterations;
}

/// True when some pixel's depth lies in the range the map integrates (a first frame without any cannot
/// start the map: its sub-map would stay empty and every later frame would be lost against it).
bool has_mappable_depth(const cv::Mat& depth, const map::TsdfConfig& tsdf) {
  const float lo = static_cast<float>(tsdf.min_depth), hi = static_cast<float>(tsdf.max_depth);
  for (int v = 0; v < depth.rows; ++v) {
    const float* row = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u)
      if (row[u] >= lo && row[u] <= hi) return true;  // false for NaN
  }
  return false;
}

}  // namespace

const FrameRecord& System::process(const RgbdFrame& frame) {
  assert(!released() && "System::process after release_into_global");
  finished_ = false;  // a frame after finish() may hand the back-end another keyframe
  if (frame.depth.cols != camera_.width || frame.depth.rows != camera_.height)
    throw InputError(frame.depth_path + ": depth is " + std::to_string(frame.depth.cols) + "x" +
                     std::to_string(frame.depth.rows) + ", the camera is " + std::to_string(camera_.width) +
                     "x" + std::to_string(camera_.height));
  const Stopwatch total;
  apply_backend_poses();
  collect_descriptor_relocalisation(/*wait=*/false);
  FrameRecord record;
  record.index = frame.index;
  record.timestamp = frame.timestamp;
  {  // every frame's: tracking and relocalisation use it (a map's first frame too)
    const Stopwatch stage;
    build_frame_pyramid(frame);
    record.timing.pyramid = stage.elapsed_ms();
  }

  if (config_.localise_only) {
    if (loaded_submaps_ == 0) throw InputError("localising without a map: adopt a saved map first");
    localise(frame, record);
  } else if (submaps_.size() == loaded_submaps_) {
    if (has_mappable_depth(frame.depth, config_.tsdf)) {
      // The first frame with depth is the world frame; in a loaded map, it is lost until relocalised.
      start_submap(frame, Pose::Identity(), /*lost=*/loaded_submaps_ > 0);
      integrate_and_raycast(frame, Pose::Identity(), record);
    } else {  // nothing to start the map from: no sub-map, no pose
      record.submap = -1;
      record.lost = true;
      record.lost_reason = odometry::LostReason::NoDepth;
    }
  } else {
    place(frame, track(frame, record), record);
  }
  record.timing.total = total.elapsed_ms();
  frames_.push_back(record);
  if (!config_.localise_only && !record.lost && !submaps_.back().anchored && config_.relocalisation.enabled &&
      (++frames_unanchored_ <= config_.relocalisation.every_frames ||
       frames_unanchored_ % config_.relocalisation.every_frames == 0))
    try_relocalise(frame);
  if (record.lost_reason != odometry::LostReason::NoDepth) remember_previous(frame);
  current_keypoints_.reset();
  manage_map_memory();
  return frames_.back();
}

namespace {

bool same_camera(const PinholeCamera& a, const PinholeCamera& b) {
  const auto close = [](double x, double y) { return std::abs(x - y) <= 1e-6 * std::max(1.0, std::abs(x)); };
  return a.width == b.width && a.height == b.height && close(a.fx, b.fx) && close(a.fy, b.fy) &&
         close(a.cx, b.cx) && close(a.cy, b.cy);
}

}  // namespace

std::size_t System::adopt_map(MapArchive map) {
  assert(frames_.empty() && submaps_.empty() && "System::adopt_map after the first frame");
  // The keyframes are relocalised against and verified with this run's camera.
  if (!same_camera(map.camera, camera_))
    throw InputError("the saved map was built with camera " + map.camera.to_string() + ", this run's is " +
                     camera_.to_string() + ": a map is continued with the camera that built it");
  const map::TsdfConfig tsdf = with_map_geometry(config_.tsdf, map);
  for (Submap& s : map.submaps) {
    if (!s.anchored || !s.volume) continue;
    s.id = static_cast<int>(submaps_.size());
    // The saved poses are the previous run's optimised ones: the back-end links each loaded sub-map to
    // the one before by them (a relocalisation that anchored it then is not saved).
    s.started_lost = false;
    s.loaded = true;
    submaps_.push_back(std::move(s));
  }
  if (submaps_.empty()) throw InputError("the saved map has no anchored sub-map to continue");
  loaded_submaps_ = submaps_.size();
  config_.tsdf = tsdf;
  return loaded_submaps_;
}

bool System::found_loaded_map() const {
  for (const RelocalisationEvent& r : relocalisations_)
    if (std::size_t(r.target) < loaded_submaps_) return true;
  for (std::size_t i = loaded_submaps_; i < submaps_.size(); ++i)
    if (submaps_[i].anchored) return true;
  return false;
}

void System::remember_previous(const RgbdFrame& frame) {
  if (!config_.recovery.enabled) return;
  frame.colour.copyTo(previous_colour_);
  frame.depth.copyTo(previous_depth_);
  previous_ = frames_.size() - 1;
  have_previous_ = true;
  previous_keypoints_ = std::move(current_keypoints_);  // this frame's, when the check computed them
}

place::Keypoints3d System::orb_of(const cv::Mat& colour, const cv::Mat& depth) const {
  return place::OrbMethod(config_.backend.orb).describe({colour, depth, camera_});
}

System::FeatureCheck System::feature_pose(const RgbdFrame& frame) {
  if (!have_previous_ || frame.colour.empty() || previous_colour_.empty()) return {};
  if (!previous_keypoints_) previous_keypoints_ = orb_of(previous_colour_, previous_depth_);
  if (!current_keypoints_) current_keypoints_ = orb_of(frame.colour, frame.depth);
  FeatureCheck check;
  const std::size_t enough = config_.recovery.informative_keypoints;
  check.informative = previous_keypoints_->size() >= enough && current_keypoints_->size() >= enough;
  if (const std::optional<Pose> T_last_camera =
          feature_guess(*previous_keypoints_, *current_keypoints_, config_.recovery))
    check.T_world_camera = T_world_camera(frames_[previous_]) * *T_last_camera;
  return check;
}

void System::build_frame_pyramid(const RgbdFrame& frame) {
  // Geometry-only tracking needs no intensity pyramid.
  const cv::Mat colour = config_.tracker.photometric_weight > 0.0 ? frame.colour : cv::Mat();
  pyramid_ = odometry::build_pyramid(frame.depth, colour, camera_, config_.tracker.levels,
                                     cv::Size(model_camera_.width, model_camera_.height));
}

Pose System::track(const RgbdFrame& frame, FrameRecord& record) {
  const odometry::FramePyramid& pyramid = pyramid_;
  const Pose T_world_guess = predict_T_world_camera();
  Stopwatch stage;
  Pose T_world_model = this->T_world_model();
  odometry::TrackingResult result =
      tracker_.track(prepared_model(), pyramid, T_world_model.inverse() * T_world_guess);
  if (needs_feature_check(result, T_world_guess, T_world_model))
    check_with_features(frame, pyramid, T_world_guess, result, T_world_model, record);
  record.timing.tracking = stage.elapsed_ms();
  keep_figures(result, record);
  if (!result.ok()) {
    record.lost = true;
    record.lost_reason = result.reason;
    return T_world_guess;
  }
  return compose(T_world_model, result.T_model_camera);
}

void System::localise(const RgbdFrame& frame, FrameRecord& record) {
  Stopwatch stage;
  std::optional<Pose> T_world_camera;
  std::size_t submap = model_submap_;
  // The previous frame has a pose: model_ is ray-cast there, and this one is tracked from the motion guess.
  if (!frames_.empty() && frames_.back().submap >= 0) {
    const Pose T_world_model = this->T_world_model();
    const odometry::TrackingResult result =
        tracker_.track(prepared_model(), pyramid_, T_world_model.inverse() * predict_T_world_camera());
    keep_figures(result, record);
    if (result.ok()) {
      T_world_camera = compose(T_world_model, result.T_model_camera);
    } else {
      record.lost = true;
      record.lost_reason = result.reason;
    }
  }
  if (!T_world_camera && record.lost_reason != odometry::LostReason::NoDepth && !frame.colour.empty()) {
    if (const std::optional<Relocalisation> r = relocalise(frame, keyframe_targets(loaded_submaps_))) {
      submap = std::size_t(r->submap);
      T_world_camera = compose(submaps_[submap].T_world_submap, r->T_submap_camera);
      relocalisations_.push_back(
          {frame.index, r->submap, r->submap, r->feature_inliers, r->inlier_fraction, r->T_submap_camera});
    }
  }
  record.timing.tracking = stage.elapsed_ms();
  if (!T_world_camera) {
    record.submap = -1;  // no pose
    record.lost = true;
    if (record.lost_reason == odometry::LostReason::None)
      record.lost_reason = odometry::LostReason::NotLocalised;
    return;
  }
  stage.reset();
  raycast_localisation_model(submap, *T_world_camera, frame.depth);
  record.timing.raycast = stage.elapsed_ms();
  record.submap = submaps_[model_submap_].id;
  record.T_submap_camera = T_modelsubmap_model_;
}

void System::raycast_localisation_model(std::size_t current, const Pose& T_world_camera,
                                        const cv::Mat& depth) {
  raycast_model(current, T_world_camera);
  if (model_covers(depth)) return;
  // The sub-map whose keyframe is nearest, in units of the sub-map thresholds.
  std::size_t nearest = current;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < loaded_submaps_; ++j) {
    const Pose T_keyframe_camera = submaps_[j].T_world_submap.inverse() * T_world_camera;
    const double d =
        T_keyframe_camera.translation().norm() / config_.submaps.max_translation +
        rotation_angle(T_keyframe_camera.linear()) * 180.0 / M_PI / config_.submaps.max_rotation_deg;
    if (d < best) best = d, nearest = j;
  }
  if (nearest == current) return;
  const std::size_t covered = model_.num_valid();
  raycast_model(nearest, T_world_camera);
  if (model_.num_valid() < covered) raycast_model(current, T_world_camera);
}

bool System::needs_feature_check(const odometry::TrackingResult& result, const Pose& T_world_guess,
                                 const Pose& T_world_model) const {
  const FeatureGuessConfig& c = config_.recovery;
  if (!c.enabled || result.reason == odometry::LostReason::NoDepth) return false;
  if (!result.ok()) return true;
  const Pose step = T_world_camera(frames_.back()).inverse() * T_world_guess;
  const Pose correction = T_world_guess.inverse() * T_world_model * result.T_model_camera;
  return !within(step, c.check_translation, c.check_rotation_deg) ||
         !within(correction, c.check_translation, c.check_rotation_deg);
}

/// The feature pose confirms the dense result, or tracking is redone from it (with the model ray-cast
/// there) and the better of the two results kept. Without a feature pose, or when neither result is good,
/// the wider coarse search may still find the frame. `T_world_model` follows the model the kept result used.
void System::check_with_features(const RgbdFrame& frame, const odometry::FramePyramid& pyramid,
                                 const Pose& T_world_guess, odometry::TrackingResult& result,
                                 Pose& T_world_model, FrameRecord& record) {
  const FeatureGuessConfig& c = config_.recovery;
  record.feature_checked = true;
  const FeatureCheck features = c.use_features ? feature_pose(frame) : FeatureCheck{};
  const std::optional<Pose>& T_world_feature = features.T_world_camera;
  if (T_world_feature) {
    // A dense result the features contradict is redone even when most pixels are on the model: along a
    // wall the geometry leaves a direction free, and the tracker slides with a good overlap.
    if (result.ok() && within(T_world_feature->inverse() * T_world_model * result.T_model_camera,
                              c.agree_translation, c.agree_rotation_deg))
      return;
    const std::size_t submap = model_submap_;
    const Pose T_modelsubmap_model = T_modelsubmap_model_;
    raycast_model(submap, *T_world_feature);
    const odometry::TrackingResult retry = tracker_.track(prepared_model(), pyramid, Pose::Identity());
    if (retry.ok() && (!result.ok() || retry.inlier_fraction > result.inlier_fraction)) {
      result = retry;
      T_world_model = *T_world_feature;
      record.feature_guess = true;
      return;
    }
    if (result.ok()) {
      model_submap_ = submap;  // the kept result's model (the buffer is ray-cast anew after the frame)
      T_modelsubmap_model_ = T_modelsubmap_model;
      return;
    }
  }
  if (config_.wide_search.enabled) search_wider(pyramid, T_world_guess, result, T_world_model, record);
  // A result that features able to confirm it did not confirm must overlap the model well (a kidnapped
  // camera locks onto a wall). Frames with too few keypoints say nothing either way (a textureless scene).
  if (!T_world_feature && features.informative && result.ok() &&
      result.inlier_fraction < c.unconfirmed_min_fraction) {
    result.state = odometry::TrackingState::Lost;
    result.reason = odometry::LostReason::Unconfirmed;
  }
}

void System::search_wider(const odometry::FramePyramid& pyramid, const Pose& T_world_guess,
                          odometry::TrackingResult& result, Pose& T_world_model, FrameRecord& record) const {
  const Pose T_world_buffer = this->T_world_model();  // where model_ is ray-cast now
  const odometry::TrackingResult wide = tracker_.track_wide(
      prepared_model(), pyramid, T_world_buffer.inverse() * T_world_guess, config_.wide_search);
  if (wide.ok() && (!result.ok() || wide.inlier_fraction > result.inlier_fraction)) {
    result = wide;
    T_world_model = T_world_buffer;
    record.wide_search = true;
  }
}

void System::place(const RgbdFrame& frame, const Pose& T_world_camera, FrameRecord& record) {
  const Submap& active = submaps_.back();
  const Pose T_submap_camera = active.T_world_submap.inverse() * T_world_camera;
  if (record.lost_reason == odometry::LostReason::NoDepth) {
    // Nothing to integrate or to start a sub-map from: keep the guess and the model.
    record.submap = active.id;
    record.T_submap_camera = T_submap_camera;
    return;
  }
  if (record.lost || needs_new_submap(T_submap_camera)) {
    start_submap(frame, T_world_camera, record.lost);  // invalidates `active`
    integrate_and_raycast(frame, Pose::Identity(), record);
    return;
  }
  integrate_and_raycast(frame, T_submap_camera, record);
}

void System::start_submap(const RgbdFrame& frame, const Pose& T_world_camera, bool lost) {
  if (!submaps_.empty()) {
    // The active sub-map is closed. A loss while unanchored gives up the segment: it stays unanchored.
    const bool give_up = lost && !submaps_.back().anchored;
    if (give_up) pending_reloc_.reset();
    submit_keyframe(submaps_.size() - 1, give_up);
  }
  Submap s;
  s.id = static_cast<int>(submaps_.size());
  s.T_world_submap = T_world_camera;
  s.keyframe = {frame.index, frame.timestamp,
                std::make_shared<KeyframeImages>(frame.colour.clone(), frame.depth.clone())};
  s.volume = std::make_shared<map::VolumeHandle>(map::TsdfVolume(config_.tsdf));
  s.first_frame = s.last_frame = frame.index;
  s.started_lost = lost;
  s.anchored = submaps_.empty() || (!lost && submaps_.back().anchored);
  if (lost && !submaps_.empty()) {
    segment_start_ = submaps_.size();
    frames_unanchored_ = 0;
    before_loss_orb_.reset();
    if (have_previous_ && !frames_[previous_].lost &&
        submaps_[std::size_t(frames_[previous_].submap)].anchored) {
      // The failed check of the lost frame has described it already.
      before_loss_orb_ =
          previous_keypoints_ ? *previous_keypoints_ : orb_of(previous_colour_, previous_depth_);
      before_loss_submap_ = std::size_t(frames_[previous_].submap);
      T_submap_before_loss_ = frames_[previous_].T_submap_camera;
    }
  }
  submaps_.push_back(std::move(s));
  const std::size_t closed = submaps_.size() - 2;
  if (!lost && submaps_.size() > 1 && !submaps_[closed].anchored) start_descriptor_relocalisation(closed);
}

void System::start_descriptor_relocalisation(std::size_t submap) {
  if (!places_ || !config_.relocalisation.enabled) return;
  if (reloc_task_.valid()) {  // one task at a time: the newest closed sub-map goes next
    reloc_next_ = submap;
    return;
  }
  reloc_next_.reset();
  VolumeHandles volumes;
  std::vector<Keyframe> keyframes;  // the images are shared, never modified
  std::vector<bool> anchored;
  for (std::size_t j = 0; j <= submap; ++j) {
    volumes.push_back(submaps_[j].volume);
    keyframes.push_back(submaps_[j].keyframe);
    anchored.push_back(submaps_[j].anchored);
  }
  reloc_submap_ = submap;
  reloc_task_ = std::async(
      std::launch::async, [volumes = std::move(volumes), keyframes = std::move(keyframes),
                           anchored = std::move(anchored), k = static_cast<int>(submap), places = places_,
                           camera = camera_, model_camera = model_camera_, tracker = verifier_] {
        const auto pyramid_of = [&](int j) {
          return keyframe_pyramid(keyframes[std::size_t(j)], camera, model_camera, tracker);
        };
        const odometry::FramePyramid keyframe = pyramid_of(k);
        return places->relocalise_submap(k, {volumes, keyframe, pyramid_of, tracker, model_camera}, anchored);
      });
}

void System::collect_descriptor_relocalisation(bool wait) {
  if (!reloc_task_.valid()) return;
  if (!wait && reloc_task_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  const std::vector<LoopCandidate> candidates = reloc_task_.get();
  reloc_candidates_.insert(reloc_candidates_.end(), candidates.begin(), candidates.end());
  const std::size_t active = submaps_.size() - 1;
  // The segment may have been anchored meanwhile, or given up for another one.
  const auto unanchored = [&](std::size_t i) { return !submaps_[active].anchored && i >= segment_start_; };
  const LoopCandidate* best = nullptr;
  for (const LoopCandidate& c : candidates)
    if (c.accepted && submaps_[std::size_t(c.candidate)].anchored && (!best || c.inliers > best->inliers))
      best = &c;
  if (!unanchored(reloc_submap_) || !best) {
    if (reloc_next_ && unanchored(*reloc_next_)) start_descriptor_relocalisation(*reloc_next_);
    return;
  }
  reloc_next_.reset();
  const Relocalisation r{best->candidate, best->T_candidate_submap, best->inliers,
                         std::max(best->inlier_fraction, best->reverse_inlier_fraction)};
  const Pose T_active_keyframe =
      submaps_[active].T_world_submap.inverse() * submaps_[reloc_submap_].T_world_submap;
  anchor_segment(r, T_active_keyframe, submaps_[reloc_submap_].keyframe.frame_index,
                 RelocalisationEvent::By::Descriptors);
}

void System::integrate_and_raycast(const RgbdFrame& frame, const Pose& T_submap_camera, FrameRecord& record) {
  Submap& active = submaps_.back();
  record.submap = active.id;
  Stopwatch stage;
  // Fused in the model's exposure, so that the model's colour stays one exposure as the camera's drifts.
  cv::Mat colour = frame.colour;
  if (record.photometric_gain != 1.0) frame.colour.convertTo(colour, CV_8UC3, record.photometric_gain);
  active.volume->writable().integrate(frame.depth, colour, camera_, T_submap_camera);
  record.timing.integration = stage.elapsed_ms();
  stage.reset();
  const Pose T_world_camera = active.T_world_submap * T_submap_camera;
  const std::size_t active_index = submaps_.size() - 1;
  const std::size_t preferred = model_submap();
  if (model_reusable(preferred, T_world_camera)) {
    ++model_uses_;
  } else {  // during a hand-over the previous sub-map's model, and the active one's where it falls short
    raycast_model(preferred, T_world_camera);
    record.model_raycasts = 1;
    if (preferred != active_index && !model_covers(frame.depth)) {
      raycast_model(active_index, T_world_camera);
      record.model_raycasts = 2;
    }
    model_uses_ = 1;
  }
  record.timing.raycast = stage.elapsed_ms();
  record.T_submap_camera = T_submap_camera;
  active.last_frame = frame.index;
}

void System::submit_keyframe(std::size_t last, bool force) {
  if (!backend_) return;
  for (std::size_t index = submitted_keyframes_; index <= last && index < submaps_.size(); ++index) {
    const Submap& s = submaps_[index];
    if (!s.anchored && !force) return;  // waits for its relocalisation
    backend::KeyframeJob job;
    job.keyframe = static_cast<int>(index);
    // Keyframe 0 is placed at its pose (the origin, unless a loaded map puts it elsewhere).
    job.T_previous_keyframe =
        index > 0 ? submaps_[index - 1].T_world_submap.inverse() * s.T_world_submap : s.T_world_submap;
    job.odometry_lost = s.started_lost;
    job.colour = s.keyframe.images->get().colour;
    // The sub-map is closed: nothing integrates into it any more, so its const ray-cast may run on the
    // back-end's thread while tracking still ray-casts it during the hand-over.
    job.points = [volume = std::shared_ptr<const map::VolumeHandle>(s.volume), camera = camera_] {
      return volume->pin()->raycast(camera, Pose::Identity()).points;
    };
    job.loop_constraints = loop_constraints_of(index);
    if (pending_reloc_ && pending_reloc_->to == static_cast<int>(index)) {
      auto dense = std::move(job.loop_constraints);
      job.loop_constraints = [dense, reloc = *pending_reloc_](const std::vector<Pose>& poses) {
        std::vector<backend::RelativePoseConstraint> out = dense ? dense(poses) : decltype(out){};
        out.push_back(reloc);
        return out;
      };
      pending_reloc_.reset();
    }
    backend_->submit(std::move(job));
    submitted_keyframes_ = index + 1;
  }
}

const place::Keypoints3d& System::keyframe_orb(std::size_t submap) {
  if (keyframe_orb_.size() < submaps_.size()) keyframe_orb_.resize(submaps_.size());
  std::optional<place::Keypoints3d>& k = keyframe_orb_[submap];
  if (!k) {
    const KeyframeImages::Images kf = submaps_[submap].keyframe.images->get();
    k = orb_of(kf.colour, kf.depth);
  }
  return *k;
}

std::vector<RelocalisationTarget> System::keyframe_targets(std::size_t end) {
  std::vector<RelocalisationTarget> targets;
  for (std::size_t j = 0; j < end; ++j)
    if (submaps_[j].anchored)
      targets.push_back({submaps_[j].id, &keyframe_orb(j), Pose::Identity(), submaps_[j].volume.get()});
  return targets;
}

std::optional<Relocalisation> System::relocalise(const RgbdFrame& frame,
                                                 const std::vector<RelocalisationTarget>& targets) {
  if (targets.empty()) return std::nullopt;
  // The frame's keypoints, kept for the next frame's check as a checked frame's are.
  if (!current_keypoints_) current_keypoints_ = orb_of(frame.colour, frame.depth);
  // The pyramid built for this frame.
  return relocalise_frame(*current_keypoints_, pyramid_, targets, verifier_, model_camera_, config_.recovery,
                          config_.relocalisation);
}

void System::try_relocalise(const RgbdFrame& frame) {
  if (frame.colour.empty()) return;
  std::vector<RelocalisationTarget> targets = keyframe_targets(segment_start_);
  if (before_loss_orb_)
    targets.push_back({submaps_[before_loss_submap_].id, &*before_loss_orb_, T_submap_before_loss_,
                       submaps_[before_loss_submap_].volume.get()});
  if (const std::optional<Relocalisation> r = relocalise(frame, targets))
    anchor_segment(*r, frames_.back().T_submap_camera, frame.index);
}

/// The unanchored segment (sub-maps segment_start_ .. active) moves rigidly so that the relocalised frame
/// sits where the target sub-map puts it; the back-end gets the segment and the relocalisation constraint.
void System::anchor_segment(const Relocalisation& r, const Pose& T_active_camera, std::size_t frame_index,
                            RelocalisationEvent::By by) {
  const std::size_t active = submaps_.size() - 1;
  const Pose T_target_active = r.T_submap_camera * T_active_camera.inverse();
  const Pose T_world_active = submaps_[std::size_t(r.submap)].T_world_submap * T_target_active;
  const Pose correction = compose(T_world_active, submaps_[active].T_world_submap.inverse());
  for (std::size_t i = segment_start_; i <= active; ++i) {
    submaps_[i].T_world_submap = compose(correction, submaps_[i].T_world_submap);
    submaps_[i].anchored = true;
  }
  relocalisations_.push_back({frame_index, submaps_[active].id, r.submap, r.feature_inliers,
                              r.inlier_fraction, T_target_active, by});
  pending_reloc_ =
      backend::RelativePoseConstraint{r.submap, static_cast<int>(active), T_target_active,
                                      config_.loops.sigma_translation, config_.loops.sigma_rotation};
  if (active > 0) submit_keyframe(active - 1);  // the segment's closed sub-maps
}

/// Sub-maps 0..index are closed (nothing integrates into them any more), so the back-end's worker may
/// ray-cast them while tracking goes on; the callable holds the volumes (owned by submaps_, which outlive
/// the back-end) and the keyframe images it needs.
std::function<std::vector<backend::RelativePoseConstraint>(const std::vector<Pose>&)>
System::loop_constraints_of(std::size_t index) const {
  const bool lost = submaps_[index].started_lost;
  const bool dense = config_.loops.enabled && (index >= 2 || (index == 1 && lost));
  if (!dense && !places_) return {};
  VolumeHandles volumes;
  std::vector<Keyframe> keyframes;  // the images are shared, never modified
  for (std::size_t j = 0; j <= index; ++j) {
    volumes.push_back(submaps_[j].volume);
    keyframes.push_back(submaps_[j].keyframe);
  }
  return [volumes, keyframes, k = static_cast<int>(index), lost, dense, places = places_, log = loop_log_,
          camera = camera_, model_camera = model_camera_, tracker = verifier_,
          config = config_.loops](const std::vector<Pose>& poses) {
    const auto pyramid_of = [&](int j) {
      return keyframe_pyramid(keyframes[std::size_t(j)], camera, model_camera, tracker);
    };
    const auto pyramid = pyramid_of(k);
    std::vector<backend::RelativePoseConstraint> out;
    if (dense) out = align_to_older_submaps(k, lost, pyramid, volumes, poses, tracker, model_camera, config);
    log->add_dense(k, out);
    if (places) {
      SubmapViews views{volumes, pyramid, pyramid_of, tracker, model_camera};
      for (const auto& c : out) views.linked.push_back(c.from);
      for (const auto& c :
           places->add_submap(k, views, config.sigma_translation, config.sigma_rotation, *log))
        out.push_back(c);
    }
    return out;
  };
}

std::vector<LoopCandidate> System::loop_candidates() const {
  return loop_log_ ? loop_log_->entries() : std::vector<LoopCandidate>{};
}

std::vector<PlaceTiming> System::place_timings() const {
  return places_ ? places_->timings() : std::vector<PlaceTiming>{};
}

/// Optimised sub-maps take their new poses; later ones (not yet optimised) move rigidly with the newest
/// optimised one, so the active sub-map stays consistent with the frames tracked in it.
void System::apply_backend_poses() {
  std::vector<Pose> poses;
  if (!backend_ || !backend_->latest_poses(poses, backend_version_) || poses.empty()) return;
  const std::size_t m = std::min(poses.size(), submaps_.size());
  const Pose correction = compose(poses[m - 1], submaps_[m - 1].T_world_submap.inverse());
  for (std::size_t i = 0; i < submaps_.size(); ++i)
    submaps_[i].T_world_submap =
        i < m ? orthonormalize(poses[i]) : compose(correction, submaps_[i].T_world_submap);
}

void System::finish(Finish how) {
  finished_ = true;
  if (submaps_.empty()) return;
  while (reloc_task_.valid()) collect_descriptor_relocalisation(/*wait=*/true);  // and the ones queued
  if (backend_) {
    if (how == Finish::Complete) {
      submit_keyframe(submaps_.size() - 1, /*force=*/true);
      if (config_.backend.final_global_ba) backend_->request_global_ba();
    }
    backend_->finish();
    apply_backend_poses();
    anchor_by_loops();
  }
  map_memory_.wait();
  keep_the_largest_map();
}

std::pair<std::size_t, std::size_t> System::segment_of(std::size_t i) const {
  std::size_t first = i, end = i + 1;
  while (first > 0 && !submaps_[first].started_lost) --first;
  while (end < submaps_.size() && !submaps_[end].started_lost) ++end;
  return {first, end};
}

/// The map is the anchored sub-maps; a segment that never joined them but holds more frames with a pose
/// replaces them (ORB-SLAM3 saves its biggest map for the same reason): a camera lost in its first frames
/// and never relocalised keeps the rest of the run. The world frame moves to the new map's first keyframe.
void System::keep_the_largest_map() {
  if (loaded_submaps_ > 0) return;                         // a loaded map stays the map (adopt_map)
  std::vector<std::size_t> frames_in(submaps_.size(), 0);  // frames with a pose in their sub-map, per sub-map
  for (const FrameRecord& f : frames_)
    if (f.submap >= 0 && f.lost_reason != odometry::LostReason::NoDepth) ++frames_in[std::size_t(f.submap)];
  std::size_t anchored = 0, best = 0, best_first = 0;
  for (std::size_t i = 0; i < submaps_.size(); ++i)
    if (submaps_[i].anchored) anchored += frames_in[i];
  for (std::size_t first = 0; first < submaps_.size();) {
    const std::size_t end = segment_of(first).second;
    std::size_t n = 0;
    for (std::size_t i = first; i < end; ++i) n += submaps_[i].anchored ? 0 : frames_in[i];
    if (n > best) best = n, best_first = first;
    first = end;
  }
  if (best <= anchored) return;
  const std::size_t end = segment_of(best_first).second;
  const Pose T_new_world = submaps_[best_first].T_world_submap.inverse();
  for (std::size_t i = 0; i < submaps_.size(); ++i) {
    submaps_[i].anchored = i >= best_first && i < end;
    submaps_[i].T_world_submap = compose(T_new_world, submaps_[i].T_world_submap);
  }
  largest_map_kept_ = true;
}

void System::anchor_by_loops() {
  const std::vector<LoopCandidate> loops = loop_candidates();
  for (bool changed = true; changed;) {
    changed = false;
    for (const LoopCandidate& l : loops) {
      if (!l.accepted) continue;
      const std::size_t a = std::size_t(l.submap), b = std::size_t(l.candidate);
      if (submaps_[a].anchored == submaps_[b].anchored) continue;
      const std::size_t loose = submaps_[a].anchored ? b : a, fixed = loose == a ? b : a;
      const auto [first, end] = segment_of(loose);
      for (std::size_t i = first; i < end; ++i) submaps_[i].anchored = true;
      relocalisations_.push_back({submaps_[loose].keyframe.frame_index, int(loose), int(fixed), l.inliers,
                                  l.inlier_fraction,
                                  submaps_[fixed].T_world_submap.inverse() * submaps_[loose].T_world_submap,
                                  RelocalisationEvent::By::Loop});
      changed = true;
    }
  }
}

std::vector<backend::KeyframeReport> System::backend_reports() const {
  return backend_ ? backend_->reports() : std::vector<backend::KeyframeReport>{};
}

std::vector<std::string> System::backend_errors() const {
  return backend_ ? backend_->errors() : std::vector<std::string>{};
}

std::size_t System::model_submap() const {
  const std::size_t active = submaps_.size() - 1;
  const Submap& s = submaps_[active];
  const bool handing_over =
      active > 0 && !s.started_lost &&
      s.last_frame - s.first_frame < static_cast<std::size_t>(config_.submaps.handover_frames);
  return handing_over ? active - 1 : active;
}

bool System::model_covers(const cv::Mat& depth) const {
  const double scale = 1.0 / (config_.model_downscale * config_.model_downscale);
  const double frame_pixels = static_cast<double>(count_valid_depth(depth)) * scale;
  return static_cast<double>(model_.num_valid()) >= config_.submaps.handover_min_coverage * frame_pixels;
}

bool System::model_reusable(std::size_t submap, const Pose& T_world_camera) const {
  const ModelRefreshConfig& c = config_.model_refresh;
  if (model_uses_ < 1 || model_uses_ >= c.max_frames || model_submap_ != submap) return false;
  return within(T_world_model().inverse() * T_world_camera, c.max_translation, c.max_rotation_deg);
}

const odometry::PreparedModel& System::prepared_model() const {
  if (prepared_model_.empty()) prepared_model_ = tracker_.prepare(model_);
  return prepared_model_;
}

void System::raycast_model(std::size_t submap, const Pose& T_world_camera) {
  model_uses_ = 0;
  prepared_model_ = {};  // before the ray-cast writes into the buffers it shares
  model_submap_ = submap;
  T_modelsubmap_model_ = submaps_[submap].T_world_submap.inverse() * T_world_camera;
  submaps_[submap].volume->pin()->raycast(model_camera_, T_modelsubmap_model_, model_);
}

Pose System::T_world_model() const {
  return submaps_[model_submap_].T_world_submap * T_modelsubmap_model_;
}

Pose System::predict_T_world_camera() const {
  const std::size_t n = frames_.size();
  if (n == 1 || frames_[n - 2].submap < 0) return T_world_camera(frames_[n - 1]);  // no velocity yet
  return odometry::predict_constant_velocity(T_world_camera(frames_[n - 2]), T_world_camera(frames_[n - 1]));
}

bool System::needs_new_submap(const Pose& T_submap_camera) const {
  // The keyframe is the sub-map's origin, so the camera's motion from it is T_submap_camera itself.
  return !within(T_submap_camera, config_.submaps.max_translation, config_.submaps.max_rotation_deg);
}

std::size_t System::lost_frames() const {
  std::size_t n = 0;
  for (const auto& f : frames_) n += f.lost ? 1 : 0;
  return n;
}

Pose System::T_world_camera(const FrameRecord& record) const {
  if (record.submap < 0) return Pose::Identity();  // before the map started
  return submaps_[static_cast<std::size_t>(record.submap)].T_world_submap * record.T_submap_camera;
}

bool System::pose_known(const FrameRecord& record) const {
  return record.submap >= 0 && submaps_[static_cast<std::size_t>(record.submap)].anchored &&
         record.lost_reason != odometry::LostReason::NoDepth;
}

double System::tracked_fraction() const {
  std::size_t known = 0;
  for (const auto& f : frames_) known += pose_known(f) ? 1 : 0;
  return frames_.empty() ? 0.0 : static_cast<double>(known) / static_cast<double>(frames_.size());
}

std::vector<io::StampedPose> System::trajectory() const {
  std::vector<io::StampedPose> out;
  out.reserve(frames_.size());
  for (const auto& f : frames_)
    if (pose_known(f)) out.push_back({f.timestamp, T_world_camera(f)});
  return out;
}

map::TsdfVolume System::fuse_global() const {
  assert(!released() && "System::fuse_global after release_into_global");
  map::TsdfVolume global(config_.tsdf);
  for (const auto& s : submaps_)
    if (s.anchored) map::fuse_into(global, *s.volume->pin(), s.T_world_submap);
  return global;
}

map::TsdfVolume System::release_into_global() {
  assert(finished_ && "System::release_into_global before finish()");
  assert(!released() && "System::release_into_global called twice");
  return fuse_and_release(submaps_, config_.tsdf);
}

std::vector<SubmapStorage> System::storage() const {
  std::vector<SubmapStorage> out;
  for (const Submap& s : submaps_) out.push_back({s.volume, s.keyframe.images});
  return out;
}

void System::manage_map_memory() {
  const std::pair<std::size_t, std::size_t> seen{submaps_.size(), model_submap_};
  if (submaps_.empty()) return;
  // Also between sub-map changes when the process has grown past the budget (the active sub-map grows).
  if (seen == map_memory_seen_ && !map_memory_.should_spill(storage())) return;
  std::vector<bool> warm(submaps_.size(), false);
  warm[model_submap_] = true;
  if (!config_.localise_only) {  // the active sub-map, and the recent ones the hand-over and back-end read
    const std::size_t active = submaps_.size() - 1;
    const std::size_t recent = static_cast<std::size_t>(config_.map_memory.keep_recent);
    for (std::size_t k = 0; k <= recent && k <= active; ++k) warm[active - k] = true;
  }
  if (map_memory_.update(storage(), warm)) map_memory_seen_ = seen;
}

MapMemoryReport System::map_memory_report() const {
  return map_memory_.report(storage());
}

std::size_t System::map_memory_bytes() const {
  std::size_t bytes = 0;
  for (const auto& s : submaps_) {
    if (s.volume) bytes += s.volume->memory_bytes();
    if (s.keyframe.images) bytes += s.keyframe.images->memory_bytes();
  }
  return bytes;
}

}  // namespace fdslam::pipeline
