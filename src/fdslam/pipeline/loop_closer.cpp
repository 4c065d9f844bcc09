#include "fdslam/pipeline/loop_closer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fdslam::pipeline {

namespace {

/// LoopInjection's wrong candidate for closed sub-map k, or nullopt when k gets none: T_j_k at the
/// back-end's poses (j = k - 2), moved and turned by the configured amounts.
std::optional<LoopCandidate> injected_candidate(int k, const std::vector<Pose>& poses,
                                                const LoopInjection& inject) {
  if (inject.every <= 0 || k < 2 || k % inject.every != 0) return std::nullopt;
  const int j = k - 2;
  Pose offset = Pose::Identity();
  offset.linear() = Eigen::AngleAxisd(inject.rotation_deg * std::numbers::pi / 180.0,
                                      Vec3(0.2, 1.0, 0.1).normalized())
                        .toRotationMatrix();
  offset.translation() = inject.translation * Vec3(1.0, 0.3, 0.5).normalized();
  LoopCandidate c;
  c.submap = k;
  c.candidate = j;
  c.rank = -2;
  c.T_candidate_submap = poses[std::size_t(j)].inverse() * poses[std::size_t(k)] * offset;
  return c;
}

}  // namespace

LoopCloser::LoopCloser(const LoopAlignmentConfig& config, const PinholeCamera& camera,
                       std::shared_ptr<const AlignmentVerifier> verifier,
                       std::shared_ptr<PlaceDatabase> places, const MotionLimits& motion)
    : config_(config),
      motion_(motion),
      camera_(camera),
      verifier_(std::move(verifier)),
      places_(std::move(places)) {}

LoopCloser::Search LoopCloser::search(const Atlas& atlas, std::size_t index) const {
  const bool lost = atlas.submap(index).started_lost;
  // Sub-map k-1 is linked by odometry, unless k started lost.
  const bool dense = config_.enabled && (index >= 2 || (index == 1 && lost));
  if (!dense && !places_ && config_.inject.every <= 0) return {};
  // Sub-map i's link to i-1 is a guess when it started lost and the two are not both anchored.
  std::vector<double> lost_s(index + 1, 0.0);
  for (std::size_t i = 1; i <= index; ++i) lost_s[i] = atlas.guessed_link_s(i);
  return [volumes = atlas.volumes(index + 1), keyframes = atlas.keyframes(index + 1),
          lost_s = std::move(lost_s), k = static_cast<int>(index), lost, dense, places = places_, log = log_,
          camera = camera_, verifier = verifier_, config = config_,
          motion = motion_](const std::vector<Pose>& poses) {
    const Chain chain{poses, lost_s, config.odometry, motion};
    const auto pyramid_of = [&](int j) {
      return verifier->keyframe_pyramid(keyframes[std::size_t(j)], camera);
    };
    // An accepted loop must agree with the odometry chain between its sub-maps (where there is one).
    // The loops of k accepted so far (near the pose guess first): a later one that contradicts them waits
    // (is refused; a false loop is worse than a missed one).
    std::vector<const LoopCandidate*> kept;
    const auto veto = [&](const LoopCandidate& c) -> std::string {
      // Across a loss no odometry checks the alignment itself: the stricter evidence, and the motion bound.
      std::string why = chain.linked(c.candidate, k) ? std::string() : verifier->unlinked_failure(c.scores);
      if (why.empty()) why = odometry_disagreement(c.candidate, k, c.T_candidate_submap, chain);
      for (const LoopCandidate* other : kept)
        if (why.empty())
          why = loops_disagree(c.candidate, c.T_candidate_submap, other->candidate, other->T_candidate_submap,
                               chain);
      return why;
    };
    const auto pyramid = pyramid_of(k);
    std::vector<LoopCandidate> tried;
    if (dense) tried = align_to_older_submaps(k, lost, {pyramid, volumes, pyramid_of}, poses, *verifier, config);
    if (auto injected = injected_candidate(k, poses, config.inject)) {
      LoopCandidate& c = *injected;
      if (config.inject.skip_verification) {
        c.accepted = c.tracked = true;
        c.reason = "injected, not verified";
      } else {
        SurfaceImage model;
        const std::size_t j = std::size_t(c.candidate);
        const AlignmentCheck check =
            verifier->verify_alignment(*volumes[j], c.T_candidate_submap, pyramid, model,
                                       {[&] { return pyramid_of(int(j)); }, volumes[std::size_t(k)].get()});
        c.take(check);
        c.reason = check.accepted ? "injected" : "injected: " + check.why_not();
      }
      tried.push_back(c);
    }
    std::vector<backend::RelativePoseConstraint> out;
    for (LoopCandidate& c : tried) {
      if (c.accepted && (c.rank == -1 || !config.inject.skip_verification)) c.refuse(veto(c));
      if (c.accepted) kept.push_back(&c);
    }
    for (const LoopCandidate* c : kept)
      out.push_back({c->candidate, k, c->T_candidate_submap, config.sigma_translation, config.sigma_rotation});
    log->add(tried);
    if (places) {
      SubmapViews views{volumes, pyramid, pyramid_of, *verifier};
      for (const auto& c : out) views.linked.push_back(c.from);
      for (const auto& c :
           places->add_submap(k, views, config.sigma_translation, config.sigma_rotation, *log, veto))
        out.push_back(c);
    }
    for (auto& c : out) c.robust_scale = config.robust_scale;
    return out;
  };
}

std::vector<PlaceTiming> LoopCloser::timings() const {
  return places_ ? places_->timings() : std::vector<PlaceTiming>{};
}

}  // namespace fdslam::pipeline
