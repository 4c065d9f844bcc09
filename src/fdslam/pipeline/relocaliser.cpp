#include "fdslam/pipeline/relocaliser.hpp"

#include <algorithm>
#include <chrono>

#include "fdslam/registration/orb_method.hpp"

namespace fdslam::pipeline {

Relocaliser::Relocaliser(const PipelineConfig& config, const PinholeCamera& camera,
                         std::shared_ptr<const AlignmentVerifier> verifier,
                         std::shared_ptr<PlaceDatabase> places)
    : config_(config), camera_(camera), verifier_(std::move(verifier)), places_(std::move(places)) {}

Relocaliser::~Relocaliser() {
  if (task_.valid()) task_.wait();
}

const registration::Keypoints3d& Relocaliser::keyframe_orb(const Atlas& atlas, std::size_t submap) {
  if (keyframe_orb_.size() < atlas.submaps().size()) keyframe_orb_.resize(atlas.submaps().size());
  std::optional<registration::Keypoints3d>& k = keyframe_orb_[submap];
  if (!k) {
    const KeyframeImages::Images kf = atlas.submap(submap).keyframe.images->get();
    k = registration::OrbMethod(config_.backend.orb).describe({kf.colour, kf.depth, camera_});
  }
  return *k;
}

std::vector<RelocalisationTarget> Relocaliser::keyframe_targets(const Atlas& atlas, std::size_t end) {
  std::vector<RelocalisationTarget> targets;
  for (std::size_t j = 0; j < end; ++j) {
    const Submap& s = atlas.submap(j);
    if (s.anchored)
      targets.push_back({s.id, &keyframe_orb(atlas, j), Pose::Identity(), s.volume.get(),
                         [this, &s] { return verifier_->keyframe_pyramid(s.keyframe, camera_); }});
  }
  return targets;
}

std::optional<Relocalisation> Relocaliser::relocalise(const RgbdFrame& frame, Frontend& frontend,
                                                      const Atlas& atlas, std::size_t end) {
  return relocalise(frame, frontend, keyframe_targets(atlas, end));
}

std::optional<Relocalisation> Relocaliser::relocalise(
    const RgbdFrame& frame, Frontend& frontend, const std::vector<RelocalisationTarget>& targets) const {
  if (targets.empty()) return std::nullopt;
  // The frame's keypoints are computed once, and kept for the next frame's check as a checked frame's are.
  return relocalise_frame(frontend.current_keypoints(frame), frontend.pyramid(), targets, *verifier_,
                          config_.recovery, config_.relocalisation);
}

void Relocaliser::segment_lost(std::optional<Frontend::TrackedView> before_loss) {
  frames_unanchored_ = 0;
  before_loss_ = std::move(before_loss);
}

std::optional<SegmentAnchor> Relocaliser::track_unanchored(const RgbdFrame& frame, Frontend& frontend,
                                                           const Atlas& atlas) {
  const int every = config_.relocalisation.every_frames;
  if (!config_.relocalisation.enabled || !(++frames_unanchored_ <= every || frames_unanchored_ % every == 0))
    return std::nullopt;
  if (frame.colour.empty()) return std::nullopt;
  std::vector<RelocalisationTarget> targets = keyframe_targets(atlas, atlas.unanchored_segment_start());
  if (before_loss_) {
    const Submap& s = atlas.submap(before_loss_->submap);
    targets.push_back({s.id, &before_loss_->orb, before_loss_->T_submap_camera, s.volume.get(),
                       [this, &s] { return verifier_->keyframe_pyramid(s.keyframe, camera_); }});
  }
  const std::optional<Relocalisation> r = relocalise(frame, frontend, targets);
  if (!r) return std::nullopt;
  return SegmentAnchor{*r, atlas.frames().back().T_submap_camera, frame.index,
                       RelocalisationEvent::By::Frame};
}

void Relocaliser::submap_closed(const Atlas& atlas, std::size_t submap) {
  if (!places_ || !config_.relocalisation.enabled) return;
  if (task_.valid()) {  // one task at a time: the newest closed sub-map goes next
    next_ = submap;
    return;
  }
  start_task(atlas, submap);
}

void Relocaliser::start_task(const Atlas& atlas, std::size_t submap) {
  next_.reset();
  std::vector<bool> anchored;
  for (std::size_t j = 0; j <= submap; ++j) anchored.push_back(atlas.submap(j).anchored);
  task_submap_ = submap;
  task_ = std::async(
      std::launch::async, [volumes = atlas.volumes(submap + 1), keyframes = atlas.keyframes(submap + 1),
                           anchored = std::move(anchored), k = static_cast<int>(submap), places = places_,
                           verifier = verifier_, camera = camera_] {
        const auto pyramid_of = [&](int j) {
          return verifier->keyframe_pyramid(keyframes[std::size_t(j)], camera);
        };
        const odometry::FramePyramid keyframe = pyramid_of(k);
        return places->relocalise_submap(k, {volumes, keyframe, pyramid_of, *verifier}, anchored);
      });
}

std::optional<SegmentAnchor> Relocaliser::collect(const Atlas& atlas, bool wait) {
  if (!task_.valid()) return std::nullopt;
  wait = wait || config_.synchronous_backend;  // repeatable: the result does not depend on thread timing
  if (!wait && task_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return std::nullopt;
  std::vector<LoopCandidate> found = task_.get();
  for (LoopCandidate& c : found)  // no odometry checks a relocalisation: the stricter evidence
    if (c.accepted) c.refuse(verifier_->unlinked_failure(c.scores));
  candidates_.insert(candidates_.end(), found.begin(), found.end());
  const std::size_t active = atlas.active_index();
  // The segment may have been anchored meanwhile, or given up for another one.
  const auto unanchored = [&](std::size_t i) {
    return !atlas.submap(active).anchored && i >= atlas.unanchored_segment_start();
  };
  const LoopCandidate* best = nullptr;
  for (const LoopCandidate& c : found)
    if (c.accepted && atlas.submap(std::size_t(c.candidate)).anchored && (!best || c.inliers > best->inliers))
      best = &c;
  if (!unanchored(task_submap_) || !best) {
    if (next_ && unanchored(*next_)) start_task(atlas, *next_);
    return std::nullopt;
  }
  next_.reset();
  const Relocalisation r{best->candidate, best->T_candidate_submap, best->inliers,
                         std::max(best->inlier_fraction, best->reverse_inlier_fraction), best->scores};
  const Pose T_active_keyframe =
      atlas.submap(active).T_world_submap.inverse() * atlas.submap(task_submap_).T_world_submap;
  return SegmentAnchor{r, T_active_keyframe, atlas.submap(task_submap_).keyframe.frame_index,
                       RelocalisationEvent::By::Descriptors};
}

}  // namespace fdslam::pipeline
