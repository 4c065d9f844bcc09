#include "fdslam/pipeline/place_recognition.hpp"

#include <algorithm>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/pipeline/pipeline_fields.hpp"
#include "fdslam/place/learned_method.hpp"
#include "fdslam/registration/keypoints.hpp"

namespace fdslam::pipeline {

void PlaceRecognitionConfig::validate() const {
  validate_fields("place_recognition", *this);
}

namespace {

place::DescriptorModel load_model(const PlaceRecognitionConfig& config) {
  try {
    return place::DescriptorModel::load(config.model.empty() ? place::default_model_path() : config.model);
  } catch (const InputError& e) {
    throw InputError(
        std::string(e.what()) +
        " (the place-recognition model: set pipeline.place_recognition.model to another file, or "
        "pipeline.place_recognition.enabled: false to run without learned loops)");
  }
}

}  // namespace

PlaceDatabase::PlaceDatabase(const PlaceRecognitionConfig& config)
    : config_(config), model_(load_model(config)), index_(model_.config().global_dim) {
  config_.validate();
}

std::optional<place::CloudDescriptors> PlaceDatabase::describe(const map::TsdfVolume& volume) const {
  const place::CloudExtraction e = place::extract_cloud(volume, config_.cloud);
  if (e.status != place::CloudStatus::Ok || e.cloud.size() < std::size_t(model_.config().k_local))
    return std::nullopt;
  std::lock_guard lock(model_mutex_);
  return model_.describe(e.cloud);
}

std::vector<LoopCandidate> PlaceDatabase::match(int k, const place::CloudDescriptors& query,
                                                const std::function<bool(int)>& is_candidate,
                                                const SubmapViews& views, PlaceTiming& timing) const {
  Stopwatch clock;
  // The nearest stored sub-maps that may be candidates; their keypoints copied out of the lock.
  std::vector<place::IndexHit> hits;
  std::vector<registration::Keypoints3d> stored;
  {
    std::lock_guard lock(data_mutex_);
    hits = index_.nearest(query.global, index_.size());
    hits.erase(std::remove_if(hits.begin(), hits.end(),
                              [&](const place::IndexHit& h) { return !is_candidate(int(h.id)); }),
               hits.end());
    if (hits.size() > std::size_t(config_.candidates)) hits.resize(std::size_t(config_.candidates));
    for (const place::IndexHit& h : hits) stored.push_back(keypoints_[std::size_t(h.id)]);
  }
  timing.retrieval_ms = clock.elapsed_ms();
  clock.reset();
  const registration::Keypoints3d keypoints = place::keypoints_of(query);
  registration::MatchConfig match;
  registration::RansacConfig ransac;
  ransac.inlier_threshold = config_.inlier_threshold;
  ransac.min_inliers = config_.min_inliers;
  std::vector<LoopCandidate> out;
  for (std::size_t rank = 0; rank < hits.size(); ++rank) {
    LoopCandidate c;
    c.submap = k;
    c.candidate = static_cast<int>(hits[rank].id);
    c.rank = static_cast<int>(rank);
    c.distance = hits[rank].distance;
    if (std::find(views.linked.begin(), views.linked.end(), c.candidate) != views.linked.end()) {
      c.reason = "linked";
      out.push_back(c);
      continue;
    }
    const registration::Registration r =
        registration::register_keypoints({{&stored[rank], &keypoints}}, match, ransac);
    c.matches = r.correspondences;
    c.inliers = r.estimate.inliers.size();
    if (!r.estimate.found) {
      c.reason = "few inliers";
    } else {
      verify(c, r.estimate.T_a_b, views);
    }
    out.push_back(c);
  }
  timing.alignment_ms = clock.elapsed_ms();
  return out;
}

/// Dense verification of candidate c at the RANSAC pose T_j_k: k's keyframe against sub-map j's ray-cast,
/// then, when that overlaps too little, j's keyframe against sub-map k's.
void PlaceDatabase::verify(LoopCandidate& c, const Pose& T_ransac, const SubmapViews& views) const {
  const std::size_t j = std::size_t(c.candidate), k = std::size_t(c.submap);
  SurfaceImage model;
  // The second look's other side when sub-map `target` is aligned to from sub-map `view`'s keyframe.
  const auto other_side = [&](std::size_t target, std::size_t view) {
    CounterEvidence other{{}, views.volumes[view].get()};
    if (views.older_keyframe)
      other.target_keyframe = [&views, target, k] {
        return target == k ? views.keyframe : views.older_keyframe(int(target));
      };
    return other;
  };
  const AlignmentCheck there =
      views.verifier.verify_alignment(*views.volumes[j], T_ransac, views.keyframe, model, other_side(j, k));
  c.take(there);
  const Pose T_j_k = there.T_target_view;
  if (there.accepted) return;
  c.reason = there.why_not();
  // A second look that failed is final; a small overlap from k's side is tried from j's.
  if (!there.tracked || !there.scores.failed.empty() || !views.older_keyframe) return;
  // The other way: j's keyframe (the origin of sub-map j) against sub-map k seen from there.
  const AlignmentCheck back =
      views.verifier.verify_alignment(*views.volumes[k], T_j_k.inverse(), views.older_keyframe(int(j)), model,
                                      other_side(k, j));
  const Pose T_k_j = back.T_target_view;
  c.verify_ms += back.ms;
  if (!back.tracked || !views.verifier.agree(T_j_k, T_k_j)) return;
  c.reverse_inlier_fraction = back.inlier_fraction;
  if (back.scores.directions > 0) c.scores = back.scores;
  if (!back.accepted) {
    c.reason = back.why_not();
    return;
  }
  c.accepted = true;
  c.reason.clear();
  c.T_candidate_submap = T_k_j.inverse();  // the alignment that overlaps more
}

std::vector<backend::RelativePoseConstraint> PlaceDatabase::add_submap(int k, const SubmapViews& views,
                                                                       double sigma_translation,
                                                                       double sigma_rotation,
                                                                       LoopLog& loop_log, const Veto& veto) {
  PlaceTiming timing{k, 0.0, 0.0, 0.0};
  Stopwatch clock;
  const std::optional<place::CloudDescriptors> query = describe(*views.volumes[std::size_t(k)]->pin());
  timing.describe_ms = clock.elapsed_ms();
  std::vector<backend::RelativePoseConstraint> out;
  if (query) {
    // Older sub-maps, skipping the recent ones (ids >= k - skip_recent: the odometry links them).
    const auto older = [&](int j) { return j < k - config_.skip_recent; };
    std::vector<LoopCandidate> log = match(k, *query, older, views, timing);
    if (veto)
      for (LoopCandidate& c : log)
        if (c.accepted) c.refuse(veto(c));
    for (const LoopCandidate& c : log)
      if (c.accepted)
        out.push_back({c.candidate, k, c.T_candidate_submap, sigma_translation, sigma_rotation});
    loop_log.add(log);
  }
  std::lock_guard lock(data_mutex_);
  if (keypoints_.size() <= std::size_t(k)) keypoints_.resize(std::size_t(k) + 1);
  if (query) {
    keypoints_[std::size_t(k)] = place::keypoints_of(*query);
    index_.add(k, query->global);
  }
  timings_.push_back(timing);
  return out;
}

std::vector<LoopCandidate> PlaceDatabase::relocalise_submap(int k, const SubmapViews& views,
                                                            const std::vector<bool>& anchored) const {
  PlaceTiming timing{k, 0.0, 0.0, 0.0};
  const std::optional<place::CloudDescriptors> query = describe(*views.volumes[std::size_t(k)]->pin());
  if (!query) return {};
  const auto is_anchored = [&](int j) { return j < int(anchored.size()) && anchored[std::size_t(j)]; };
  return match(k, *query, is_anchored, views, timing);
}

void LoopLog::add(const std::vector<LoopCandidate>& candidates) {
  std::lock_guard lock(mutex_);
  entries_.insert(entries_.end(), candidates.begin(), candidates.end());
}

std::vector<LoopCandidate> LoopLog::entries() const {
  std::lock_guard lock(mutex_);
  return entries_;
}

std::vector<PlaceTiming> PlaceDatabase::timings() const {
  std::lock_guard lock(data_mutex_);
  return timings_;
}

}  // namespace fdslam::pipeline
