#include "fdslam/pipeline/backend_link.hpp"

namespace fdslam::pipeline {

BackendLink::BackendLink(const PipelineConfig& config, const PinholeCamera& camera)
    : camera_(camera),
      final_global_ba_(config.backend.final_global_ba),
      synchronous_(config.synchronous_backend) {
  if (config.use_backend) backend_ = std::make_unique<backend::SparseBackend>(camera, config.backend);
}

BackendLink::~BackendLink() = default;

void BackendLink::submit_closed(const Atlas& atlas, std::size_t last, const LoopCloser& loops, bool force) {
  if (!backend_) return;
  const std::vector<Submap>& submaps = atlas.submaps();
  for (std::size_t index = submitted_; index <= last && index < submaps.size(); ++index) {
    const Submap& s = submaps[index];
    if (!s.anchored && !force) return;  // waits for its relocalisation
    backend::KeyframeJob job;
    job.keyframe = static_cast<int>(index);
    // Keyframe 0 is placed at its pose (the origin, unless a loaded map puts it elsewhere).
    job.T_previous_keyframe =
        index > 0 ? submaps[index - 1].T_world_submap.inverse() * s.T_world_submap : s.T_world_submap;
    job.odometry_lost = s.started_lost;
    job.colour = s.keyframe.images->get().colour;
    // The sub-map is closed: nothing integrates into it any more, so its const ray-cast may run on the
    // back-end's thread while tracking still ray-casts it during the hand-over.
    job.points = [volume = std::shared_ptr<const map::VolumeHandle>(s.volume), camera = camera_] {
      return volume->pin()->raycast(camera, Pose::Identity()).points;
    };
    job.loop_constraints = loops.search(atlas, index);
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
    submitted_ = index + 1;
    if (synchronous_) backend_->finish();  // the job's poses are published before the next frame
  }
}

void BackendLink::apply_poses(Atlas& atlas) {
  std::vector<Pose> poses;
  if (!backend_ || !backend_->latest_poses(poses, version_) || poses.empty()) return;
  atlas.apply_optimised_poses(poses);
}

void BackendLink::finish(Atlas& atlas, const LoopCloser& loops, bool complete) {
  if (!backend_) return;
  if (complete) {
    submit_closed(atlas, atlas.active_index(), loops, /*force=*/true);
    if (final_global_ba_) backend_->request_global_ba();
  }
  backend_->finish();
  apply_poses(atlas);
}

std::vector<backend::KeyframeReport> BackendLink::reports() const {
  return backend_ ? backend_->reports() : std::vector<backend::KeyframeReport>{};
}

std::vector<std::string> BackendLink::errors() const {
  return backend_ ? backend_->errors() : std::vector<std::string>{};
}

}  // namespace fdslam::pipeline
