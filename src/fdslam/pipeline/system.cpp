#include "fdslam/pipeline/system.hpp"

#include <fmt/format.h>

#include <cassert>
#include <cmath>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/core/timer.hpp"

namespace fdslam::pipeline {

namespace {

/// The configuration a run uses, after the checks that need the camera: localising changes nothing, so it
/// runs without the back-end.
PipelineConfig checked(PipelineConfig config, const PinholeCamera& camera) {
  config.validate();
  camera.validate("input camera");
  if (camera.width % config.model_downscale != 0 || camera.height % config.model_downscale != 0)
    throw InputError("input size " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                     " is not divisible by pipeline.model_downscale " +
                     std::to_string(config.model_downscale));
  if (config.localise_only) config.use_backend = false;  // nothing changes the loaded map
  return config;
}

std::shared_ptr<PlaceDatabase> place_database(const PipelineConfig& config) {
  if (!config.use_backend || !config.place_recognition.enabled) return nullptr;
  return std::make_shared<PlaceDatabase>(config.place_recognition);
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

bool same_camera(const PinholeCamera& a, const PinholeCamera& b) {
  const auto close = [](double x, double y) { return std::abs(x - y) <= 1e-6 * std::max(1.0, std::abs(x)); };
  return a.width == b.width && a.height == b.height && close(a.fx, b.fx) && close(a.fy, b.fy) &&
         close(a.cx, b.cx) && close(a.cy, b.cy);
}

}  // namespace

System::System(const PipelineConfig& config, const PinholeCamera& camera)
    : config_(checked(config, camera)),
      camera_(camera),
      atlas_(config_.tsdf),
      map_memory_(config_.map_memory),
      frontend_(config_, camera_),
      localiser_(config_.submaps),
      verifier_(std::make_shared<const AlignmentVerifier>(config_.tracker, frontend_.model_camera(),
                                                          config_.verification)),
      places_(place_database(config_)),
      relocaliser_(config_, camera_, verifier_, places_),
      loop_closer_(config_.loops, camera_, verifier_, places_, config_.relocalisation.motion),
      backend_(config_, camera_) {}

std::size_t System::adopt_map(MapArchive map) {
  assert(atlas_.frames().empty() && atlas_.submaps().empty() && "System::adopt_map after the first frame");
  // The keyframes are relocalised against and verified with this run's camera.
  if (!same_camera(map.camera, camera_))
    throw InputError("the saved map was built with camera " + map.camera.to_string() + ", this run's is " +
                     camera_.to_string() + ": a map is continued with the camera that built it");
  if (atlas_.adopt(std::move(map)) == 0)
    throw InputError("the saved map has no anchored sub-map to continue");
  config_.tsdf = atlas_.tsdf();
  return atlas_.loaded_submaps();
}

const FrameRecord& System::process(const RgbdFrame& frame) {
  assert(!atlas_.released() && "System::process after release_into_global");
  finished_ = false;  // a frame after finish() may hand the back-end another keyframe
  if (frame.depth.cols != camera_.width || frame.depth.rows != camera_.height)
    throw InputError(frame.depth_path + ": depth is " + std::to_string(frame.depth.cols) + "x" +
                     std::to_string(frame.depth.rows) + ", the camera is " + std::to_string(camera_.width) +
                     "x" + std::to_string(camera_.height));
  const Stopwatch total;
  backend_.apply_poses(atlas_);
  if (const std::optional<SegmentAnchor> a = relocaliser_.collect(atlas_, /*wait=*/false)) anchor(*a);
  FrameRecord record;
  record.index = frame.index;
  record.timestamp = frame.timestamp;
  frontend_.begin_frame(frame, record);  // every frame's: tracking and relocalisation use it
  if (config_.localise_only) {
    if (atlas_.loaded_submaps() == 0) throw InputError("localising without a map: adopt a saved map first");
    localiser_.process(frame, record, frontend_, atlas_, relocaliser_);
  } else if (!atlas_.started()) {
    start_map(frame, record);
  } else {
    place(frame, frontend_.track(frame, atlas_, record), record);
  }
  record.timing.total = total.elapsed_ms();
  atlas_.add_frame(record);
  if (!config_.localise_only && !record.lost && !atlas_.active().anchored)
    if (const std::optional<SegmentAnchor> a = relocaliser_.track_unanchored(frame, frontend_, atlas_))
      anchor(*a);
  frontend_.end_frame(frame, atlas_);
  manage_map_memory();
  return atlas_.frames().back();
}

void System::start_map(const RgbdFrame& frame, FrameRecord& record) {
  if (!has_mappable_depth(frame.depth, config_.tsdf)) {  // nothing to start the map from: no sub-map, no pose
    record.submap = -1;
    record.lost = true;
    record.lost_reason = odometry::LostReason::NoDepth;
    return;
  }
  // The first frame with depth is the world frame; in a loaded map, it is lost until relocalised.
  start_submap(frame, Pose::Identity(), /*lost=*/atlas_.loaded_submaps() > 0);
  integrate(frame, Pose::Identity(), record);
}

void System::place(const RgbdFrame& frame, const Pose& T_world_camera, FrameRecord& record) {
  const Pose T_submap_camera = atlas_.active().T_world_submap.inverse() * T_world_camera;
  if (record.lost_reason == odometry::LostReason::NoDepth) {
    // Nothing to integrate or to start a sub-map from: keep the guess and the model.
    record.submap = atlas_.active().id;
    record.T_submap_camera = T_submap_camera;
    return;
  }
  // The keyframe is the sub-map's origin, so the camera's motion from it is T_submap_camera itself.
  if (record.lost ||
      !within(T_submap_camera, config_.submaps.max_translation, config_.submaps.max_rotation_deg)) {
    start_submap(frame, T_world_camera, record.lost);
    integrate(frame, Pose::Identity(), record);
    return;
  }
  integrate(frame, T_submap_camera, record);
}

void System::start_submap(const RgbdFrame& frame, const Pose& T_world_camera, bool lost) {
  const bool first = atlas_.submaps().empty();
  if (!first) {
    // The active sub-map is closed. A loss while unanchored gives up the segment: it stays unanchored.
    const bool give_up = lost && !atlas_.active().anchored;
    if (give_up) backend_.drop_relocalisation();
    backend_.submit_closed(atlas_, atlas_.active_index(), loop_closer_, give_up);
    if (lost) relocaliser_.segment_lost(frontend_.last_tracked_view(atlas_));
  }
  atlas_.start_submap(frame, T_world_camera, lost);
  const std::size_t n = atlas_.submaps().size();
  if (!lost && n > 1 && !atlas_.submap(n - 2).anchored) relocaliser_.submap_closed(atlas_, n - 2);
}

void System::integrate(const RgbdFrame& frame, const Pose& T_submap_camera, FrameRecord& record) {
  record.submap = atlas_.active().id;
  const Stopwatch stage;
  // Fused in the model's exposure, so that the model's colour stays one exposure as the camera's drifts.
  cv::Mat colour = frame.colour;
  if (record.photometric_gain != 1.0) frame.colour.convertTo(colour, CV_8UC3, record.photometric_gain);
  atlas_.integrate(frame, colour, camera_, T_submap_camera);
  record.timing.integration = stage.elapsed_ms();
  frontend_.refresh_model(atlas_, atlas_.active().T_world_submap * T_submap_camera, frame.depth, record);
  record.T_submap_camera = T_submap_camera;
  atlas_.extend_active(frame.index);
}

/// Why the lost segment cannot have moved from where it was guessed to be to T_target_active (the active
/// sub-map in the target's frame) in the time the camera was lost (MotionLimits), or empty.
std::string System::implausible_jump(std::size_t target, const Pose& T_target_active) const {
  const double dt = atlas_.lost_interval_s();
  if (!std::isfinite(dt)) return {};
  const Pose T_world_guess = atlas_.active().T_world_submap;
  const Pose T_world_found = atlas_.submap(target).T_world_submap * T_target_active;
  const PoseError jump = pose_error(T_world_guess, T_world_found);
  const auto [max_t, max_r] = config_.relocalisation.motion.reach(dt);
  if (jump.translation <= max_t && jump.rotation_deg <= max_r) return {};
  return fmt::format("a jump of {:.2f} m / {:.0f} deg in {:.2f} s lost (at most {:.2f} m / {:.0f} deg)",
                     jump.translation, jump.rotation_deg, dt, max_t, max_r);
}

/// The unanchored segment moves rigidly so that the relocalised view sits where the target sub-map puts
/// it; the back-end gets the segment and the relocalisation constraint.
void System::anchor(const SegmentAnchor& a) {
  const Relocalisation& r = a.relocalisation;
  const std::size_t active = atlas_.active_index();
  const Pose T_target_active = r.T_submap_camera * a.T_active_camera.inverse();
  const RelocalisationEvent event{a.frame_index, atlas_.active().id, r.submap, r.feature_inliers,
                                  r.inlier_fraction, T_target_active, r.scores, a.by};
  if (std::string why = implausible_jump(std::size_t(r.submap), T_target_active); !why.empty()) {
    atlas_.add_refused_relocalisation(event, std::move(why));
    return;
  }
  atlas_.anchor_segment(std::size_t(r.submap), T_target_active);
  atlas_.add_relocalisation(event);
  backend_.set_relocalisation({r.submap, static_cast<int>(active), T_target_active,
                               config_.loops.sigma_translation, config_.loops.sigma_rotation});
  if (active > 0) backend_.submit_closed(atlas_, active - 1, loop_closer_);  // the segment's closed sub-maps
}

void System::finish(Finish how) {
  finished_ = true;
  if (atlas_.submaps().empty()) return;
  while (relocaliser_.busy())  // and the ones queued
    if (const std::optional<SegmentAnchor> a = relocaliser_.collect(atlas_, /*wait=*/true)) anchor(*a);
  if (backend_.enabled()) {
    backend_.finish(atlas_, loop_closer_, how == Finish::Complete);
    atlas_.anchor_by_loops(loop_closer_.candidates());
  }
  map_memory_.wait();
  if (atlas_.keep_the_largest_map()) largest_map_kept_ = true;
}

map::TsdfVolume System::fuse_global() const {
  assert(!atlas_.released() && "System::fuse_global after release_into_global");
  return atlas_.fuse_global();
}

map::TsdfVolume System::release_into_global() {
  assert(finished_ && "System::release_into_global before finish()");
  assert(!atlas_.released() && "System::release_into_global called twice");
  return atlas_.release_into_global();
}

void System::manage_map_memory() {
  const std::pair<std::size_t, std::size_t> seen{atlas_.submaps().size(), frontend_.model_submap()};
  if (atlas_.submaps().empty()) return;
  // Also between sub-map changes when the process has grown past the budget (the active sub-map grows).
  if (seen == map_memory_seen_ && !map_memory_.should_spill(atlas_.storage())) return;
  std::vector<bool> warm(atlas_.submaps().size(), false);
  warm[frontend_.model_submap()] = true;
  if (!config_.localise_only) {  // the active sub-map, and the recent ones the hand-over and back-end read
    const std::size_t active = atlas_.active_index();
    const std::size_t recent = static_cast<std::size_t>(config_.map_memory.keep_recent);
    for (std::size_t k = 0; k <= recent && k <= active; ++k) warm[active - k] = true;
  }
  if (map_memory_.update(atlas_.storage(), warm)) map_memory_seen_ = seen;
}

}  // namespace fdslam::pipeline
