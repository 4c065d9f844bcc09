#include "fdslam/pipeline/atlas.hpp"

#include <algorithm>
#include <limits>

#include "fdslam/core/name_table.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/odometry/motion.hpp"

namespace fdslam::pipeline {

std::string to_string(RelocalisationEvent::By by) {
  using By = RelocalisationEvent::By;
  static constexpr NameTable<By, 3> kNames{
      {{By::Frame, "frame"}, {By::Descriptors, "descriptors"}, {By::Loop, "loop"}}};
  return name_of(kNames, by);
}

std::size_t Atlas::adopt(MapArchive map) {
  const map::TsdfConfig tsdf = with_map_geometry(tsdf_, map);
  for (Submap& s : map.submaps) {
    if (!s.anchored || !s.volume) continue;
    s.id = static_cast<int>(submaps_.size());
    // The saved poses are the previous run's optimised ones: the back-end links each loaded sub-map to
    // the one before by them (a relocalisation that anchored it then is not saved).
    s.started_lost = false;
    s.loaded = true;
    submaps_.push_back(std::move(s));
  }
  loaded_submaps_ = submaps_.size();
  if (loaded_submaps_ > 0) tsdf_ = tsdf;
  return loaded_submaps_;
}

void Atlas::start_submap(const RgbdFrame& frame, const Pose& T_world_camera, bool lost) {
  Submap s;
  s.id = static_cast<int>(submaps_.size());
  s.T_world_submap = T_world_camera;
  s.keyframe = {frame.index, frame.timestamp,
                std::make_shared<KeyframeImages>(frame.colour.clone(), frame.depth.clone())};
  s.volume = std::make_shared<map::VolumeHandle>(map::TsdfVolume(tsdf_));
  s.first_frame = s.last_frame = frame.index;
  s.started_lost = lost;
  if (lost) {
    s.unobserved_s = std::numeric_limits<double>::infinity();
    for (auto it = frames_.rbegin(); it != frames_.rend(); ++it)
      if (!it->lost) {
        s.unobserved_s = frame.timestamp - it->timestamp;
        break;
      }
  }
  s.anchored = submaps_.empty() || (!lost && submaps_.back().anchored);
  if (lost && !submaps_.empty()) segment_start_ = submaps_.size();
  submaps_.push_back(std::move(s));
}

void Atlas::integrate(const RgbdFrame& frame, const cv::Mat& colour, const PinholeCamera& camera,
                      const Pose& T_submap_camera) {
  submaps_.back().volume->writable().integrate(frame.depth, colour, camera, T_submap_camera);
}

Segment Atlas::segment_of(std::size_t i) const {
  std::size_t first = i, end = i + 1;
  while (first > 0 && !submaps_[first].started_lost) --first;
  while (end < submaps_.size() && !submaps_[end].started_lost) ++end;
  return {first, end};
}

void Atlas::anchor_segment(std::size_t target, const Pose& T_target_active) {
  const std::size_t active = active_index();
  const Pose T_world_active = submaps_[target].T_world_submap * T_target_active;
  const Pose correction = compose(T_world_active, submaps_[active].T_world_submap.inverse());
  for (std::size_t i = segment_start_; i <= active; ++i) {
    submaps_[i].T_world_submap = compose(correction, submaps_[i].T_world_submap);
    submaps_[i].anchored = true;
  }
}

double Atlas::lost_interval_s() const {
  // Back from the newest frame to the last one tracked in an anchored sub-map, adding the time between
  // consecutive frames where either is lost (the motion there is unmeasured; tracked motion, anchored or
  // not, is known).
  double lost = 0.0;
  for (std::size_t i = frames_.size(); i-- > 1;) {
    const FrameRecord &f = frames_[i], &prev = frames_[i - 1];
    if (f.lost || prev.lost) lost += f.timestamp - prev.timestamp;
    if (!prev.lost && prev.submap >= 0 && submaps_[std::size_t(prev.submap)].anchored) return lost;
  }
  return std::numeric_limits<double>::infinity();
}

double Atlas::guessed_link_s(std::size_t i) const {
  const Submap& s = submaps_.at(i);
  if (i == 0 || !s.started_lost || (s.anchored && submaps_[i - 1].anchored)) return 0.0;
  return std::max(s.unobserved_s, 1e-6);  // > 0: a guessed link
}

std::vector<RelocalisationEvent> Atlas::anchor_by_loops(const std::vector<LoopCandidate>& loops) {
  std::vector<RelocalisationEvent> events;
  for (bool changed = true; changed;) {
    changed = false;
    for (const LoopCandidate& l : loops) {
      if (!l.accepted) continue;
      const std::size_t a = std::size_t(l.submap), b = std::size_t(l.candidate);
      if (submaps_[a].anchored == submaps_[b].anchored) continue;
      const std::size_t loose = submaps_[a].anchored ? b : a, fixed = loose == a ? b : a;
      const Segment segment = segment_of(loose);
      for (std::size_t i = segment.first; i < segment.end; ++i) submaps_[i].anchored = true;
      events.push_back({submaps_[loose].keyframe.frame_index, int(loose), int(fixed), l.inliers,
                        l.inlier_fraction,
                        submaps_[fixed].T_world_submap.inverse() * submaps_[loose].T_world_submap,
                        l.scores, RelocalisationEvent::By::Loop});
      changed = true;
    }
  }
  relocalisations_.insert(relocalisations_.end(), events.begin(), events.end());
  return events;
}

bool Atlas::keep_the_largest_map() {
  if (loaded_submaps_ > 0) return false;                   // a loaded map stays the map (adopt)
  std::vector<std::size_t> frames_in(submaps_.size(), 0);  // frames with a pose in their sub-map, per sub-map
  for (const FrameRecord& f : frames_)
    if (f.submap >= 0 && f.lost_reason != odometry::LostReason::NoDepth) ++frames_in[std::size_t(f.submap)];
  std::size_t anchored = 0, best = 0, best_first = 0;
  for (std::size_t i = 0; i < submaps_.size(); ++i)
    if (submaps_[i].anchored) anchored += frames_in[i];
  for (std::size_t first = 0; first < submaps_.size();) {
    const std::size_t end = segment_of(first).end;
    std::size_t n = 0;
    for (std::size_t i = first; i < end; ++i) n += submaps_[i].anchored ? 0 : frames_in[i];
    if (n > best) best = n, best_first = first;
    first = end;
  }
  if (best <= anchored) return false;
  const std::size_t end = segment_of(best_first).end;
  const Pose T_new_world = submaps_[best_first].T_world_submap.inverse();
  for (std::size_t i = 0; i < submaps_.size(); ++i) {
    submaps_[i].anchored = i >= best_first && i < end;
    submaps_[i].T_world_submap = compose(T_new_world, submaps_[i].T_world_submap);
  }
  return true;
}

void Atlas::apply_optimised_poses(const std::vector<Pose>& poses) {
  if (poses.empty()) return;
  const std::size_t m = std::min(poses.size(), submaps_.size());
  const Pose correction = compose(poses[m - 1], submaps_[m - 1].T_world_submap.inverse());
  for (std::size_t i = 0; i < submaps_.size(); ++i)
    submaps_[i].T_world_submap =
        i < m ? orthonormalize(poses[i]) : compose(correction, submaps_[i].T_world_submap);
}

Pose Atlas::T_world_camera(const FrameRecord& record) const {
  if (record.submap < 0) return Pose::Identity();  // before the map started
  return submaps_[static_cast<std::size_t>(record.submap)].T_world_submap * record.T_submap_camera;
}

bool Atlas::pose_known(const FrameRecord& record) const {
  return record.submap >= 0 && submaps_[static_cast<std::size_t>(record.submap)].anchored &&
         record.lost_reason != odometry::LostReason::NoDepth;
}

Pose Atlas::predict_T_world_camera() const {
  const std::size_t n = frames_.size();
  if (n == 1 || frames_[n - 2].submap < 0) return T_world_camera(frames_[n - 1]);  // no velocity yet
  return odometry::predict_constant_velocity(T_world_camera(frames_[n - 2]), T_world_camera(frames_[n - 1]));
}

double Atlas::tracked_fraction() const {
  std::size_t known = 0;
  for (const auto& f : frames_) known += pose_known(f) ? 1 : 0;
  return frames_.empty() ? 0.0 : static_cast<double>(known) / static_cast<double>(frames_.size());
}

std::size_t Atlas::lost_frames() const {
  std::size_t n = 0;
  for (const auto& f : frames_) n += f.lost ? 1 : 0;
  return n;
}

std::vector<io::StampedPose> Atlas::trajectory() const {
  std::vector<io::StampedPose> out;
  out.reserve(frames_.size());
  for (const auto& f : frames_)
    if (pose_known(f)) out.push_back({f.timestamp, T_world_camera(f)});
  return out;
}

bool Atlas::found_loaded_map() const {
  for (const RelocalisationEvent& r : relocalisations_)
    if (std::size_t(r.target) < loaded_submaps_) return true;
  for (std::size_t i = loaded_submaps_; i < submaps_.size(); ++i)
    if (submaps_[i].anchored) return true;
  return false;
}

VolumeHandles Atlas::volumes(std::size_t end) const {
  VolumeHandles out;
  for (std::size_t j = 0; j < end; ++j) out.push_back(submaps_[j].volume);
  return out;
}

std::vector<Keyframe> Atlas::keyframes(std::size_t end) const {
  std::vector<Keyframe> out;
  for (std::size_t j = 0; j < end; ++j) out.push_back(submaps_[j].keyframe);
  return out;
}

map::TsdfVolume Atlas::fuse_global() const {
  map::TsdfVolume global(tsdf_);
  for (const auto& s : submaps_)
    if (s.anchored) map::fuse_into(global, *s.volume->pin(), s.T_world_submap);
  return global;
}

map::TsdfVolume Atlas::release_into_global() {
  return fuse_and_release(submaps_, tsdf_);
}

std::vector<SubmapStorage> Atlas::storage() const {
  std::vector<SubmapStorage> out;
  for (const Submap& s : submaps_) out.push_back({s.volume, s.keyframe.images});
  return out;
}

std::size_t Atlas::memory_bytes() const {
  std::size_t bytes = 0;
  for (const auto& s : submaps_) {
    if (s.volume) bytes += s.volume->memory_bytes();
    if (s.keyframe.images) bytes += s.keyframe.images->memory_bytes();
  }
  return bytes;
}

}  // namespace fdslam::pipeline
