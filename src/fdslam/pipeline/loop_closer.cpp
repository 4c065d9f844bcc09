#include "fdslam/pipeline/loop_closer.hpp"

namespace fdslam::pipeline {

LoopCloser::LoopCloser(const LoopAlignmentConfig& config, const PinholeCamera& camera,
                       std::shared_ptr<const AlignmentVerifier> verifier,
                       std::shared_ptr<PlaceDatabase> places)
    : config_(config), camera_(camera), verifier_(std::move(verifier)), places_(std::move(places)) {}

LoopCloser::Search LoopCloser::search(const Atlas& atlas, std::size_t index) const {
  const bool lost = atlas.submap(index).started_lost;
  // Sub-map k-1 is linked by odometry, unless k started lost.
  const bool dense = config_.enabled && (index >= 2 || (index == 1 && lost));
  if (!dense && !places_) return {};
  return [volumes = atlas.volumes(index + 1), keyframes = atlas.keyframes(index + 1),
          k = static_cast<int>(index), lost, dense, places = places_, log = log_, camera = camera_,
          verifier = verifier_, config = config_](const std::vector<Pose>& poses) {
    const auto pyramid_of = [&](int j) {
      return verifier->keyframe_pyramid(keyframes[std::size_t(j)], camera);
    };
    const auto pyramid = pyramid_of(k);
    std::vector<backend::RelativePoseConstraint> out;
    if (dense) out = align_to_older_submaps(k, lost, pyramid, volumes, poses, *verifier, config);
    log->add_dense(k, out);
    if (places) {
      SubmapViews views{volumes, pyramid, pyramid_of, *verifier};
      for (const auto& c : out) views.linked.push_back(c.from);
      for (const auto& c :
           places->add_submap(k, views, config.sigma_translation, config.sigma_rotation, *log))
        out.push_back(c);
    }
    return out;
  };
}

std::vector<PlaceTiming> LoopCloser::timings() const {
  return places_ ? places_->timings() : std::vector<PlaceTiming>{};
}

}  // namespace fdslam::pipeline
