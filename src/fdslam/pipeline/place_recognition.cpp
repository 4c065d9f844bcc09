#include "fdslam/pipeline/place_recognition.hpp"

#include <algorithm>
#include <cmath>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/place/keypoints.hpp"
#include "fdslam/place/learned_method.hpp"

namespace fdslam::pipeline {

void PlaceRecognitionConfig::validate() const {
  if (candidates < 1) throw InputError("place_recognition.candidates must be at least 1");
  if (skip_recent < 1) throw InputError("place_recognition.skip_recent must be at least 1");
  if (min_inliers < 3) throw InputError("place_recognition.min_inliers must be at least 3");
  if (!(inlier_threshold > 0.0) || !std::isfinite(inlier_threshold))
    throw InputError("place_recognition.inlier_threshold must be positive");
  if (!(min_inlier_fraction > 0.0) || min_inlier_fraction > 1.0)
    throw InputError("place_recognition.min_inlier_fraction must be in (0, 1]");
  if (!(reverse_agree_translation > 0.0) || !(reverse_agree_rotation_deg > 0.0))
    throw InputError("place_recognition.reverse_agree_translation and reverse_agree_rotation_deg must be "
                     "positive");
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

std::vector<backend::RelativePoseConstraint> PlaceDatabase::add_submap(
    int k, const std::vector<const map::TsdfVolume*>& volumes, const odometry::FramePyramid& keyframe,
    const std::function<odometry::FramePyramid(int)>& older_keyframe, const std::vector<int>& linked,
    const odometry::Tracker& tracker, const PinholeCamera& model_camera, double sigma_translation,
    double sigma_rotation, LoopLog& loop_log) {
  PlaceTiming timing{k, 0.0, 0.0, 0.0};
  Stopwatch clock;
  const place::CloudExtraction e = place::extract_cloud(*volumes[std::size_t(k)], config_.cloud);
  if (keypoints_.size() <= std::size_t(k)) keypoints_.resize(std::size_t(k) + 1);
  const bool usable =
      e.status == place::CloudStatus::Ok && e.cloud.size() >= std::size_t(model_.config().k_local);
  place::CloudDescriptors query;
  if (usable) {
    query = model_.describe(e.cloud);
    keypoints_[std::size_t(k)] = place::keypoints_of(query);
  }
  timing.describe_ms = clock.elapsed_ms();

  std::vector<backend::RelativePoseConstraint> out;
  std::vector<LoopCandidate> log;
  if (usable) {
    clock.reset();
    // The nearest among the older sub-maps, skipping the recent ones (ids >= k - skip_recent).
    std::vector<place::IndexHit> hits = index_.nearest(query.global, index_.size());
    hits.erase(std::remove_if(hits.begin(), hits.end(),
                              [&](const place::IndexHit& h) { return h.id >= k - config_.skip_recent; }),
               hits.end());
    if (hits.size() > std::size_t(config_.candidates)) hits.resize(std::size_t(config_.candidates));
    timing.retrieval_ms = clock.elapsed_ms();
    clock.reset();
    place::MatchConfig match;
    place::RansacConfig ransac;
    ransac.inlier_threshold = config_.inlier_threshold;
    ransac.min_inliers = config_.min_inliers;
    SurfaceImage model;
    for (std::size_t rank = 0; rank < hits.size(); ++rank) {
      const int j = static_cast<int>(hits[rank].id);
      LoopCandidate c;
      c.submap = k;
      c.candidate = j;
      c.rank = static_cast<int>(rank);
      c.distance = hits[rank].distance;
      if (std::find(linked.begin(), linked.end(), j) != linked.end()) {
        c.reason = "linked";
        log.push_back(c);
        continue;
      }
      const place::Registration r = place::register_keypoints(
          {{&keypoints_[std::size_t(j)], &keypoints_[std::size_t(k)]}}, match, ransac);
      c.matches = r.correspondences;
      c.inliers = r.estimate.inliers.size();
      if (!r.estimate.found) {
        c.reason = "few inliers";
        log.push_back(c);
        continue;
      }
      volumes[std::size_t(j)]->raycast(model_camera, r.estimate.T_a_b, model);
      const odometry::TrackingResult t = tracker.track(model, keyframe, Pose::Identity());
      c.tracked = t.ok();
      c.inlier_fraction = t.inlier_fraction;
      Pose T_j_k = r.estimate.T_a_b * t.T_model_camera;
      T_j_k.linear() = orthonormalize(T_j_k.linear());
      c.T_candidate_submap = T_j_k;
      if (!t.ok()) {
        c.reason = "not tracked (" + odometry::to_string(t.reason) + ")";
      } else if (t.inlier_fraction >= config_.min_inlier_fraction) {
        c.accepted = true;
      } else if (older_keyframe) {
        // The other way: j's keyframe (the origin of sub-map j) against sub-map k seen from there.
        volumes[std::size_t(k)]->raycast(model_camera, T_j_k.inverse(), model);
        const odometry::TrackingResult back = tracker.track(model, older_keyframe(j), Pose::Identity());
        Pose T_k_j = T_j_k.inverse() * back.T_model_camera;
        T_k_j.linear() = orthonormalize(T_k_j.linear());
        if (back.ok() && within(T_j_k * T_k_j, config_.reverse_agree_translation,
                                config_.reverse_agree_rotation_deg)) {
          c.reverse_inlier_fraction = back.inlier_fraction;
          if (back.inlier_fraction >= config_.min_inlier_fraction) {
            c.accepted = true;
            c.T_candidate_submap = T_j_k = T_k_j.inverse();  // the alignment that overlaps more
          }
        }
      }
      if (c.accepted)
        out.push_back({j, k, T_j_k, sigma_translation, sigma_rotation});
      else if (c.tracked)
        c.reason = "small overlap";
      log.push_back(c);
    }
    timing.alignment_ms = clock.elapsed_ms();
    index_.add(k, query.global);
  }
  loop_log.add(log);
  std::lock_guard lock(mutex_);
  timings_.push_back(timing);
  return out;
}

void LoopLog::add(const std::vector<LoopCandidate>& candidates) {
  std::lock_guard lock(mutex_);
  entries_.insert(entries_.end(), candidates.begin(), candidates.end());
}

void LoopLog::add_dense(int k, const std::vector<backend::RelativePoseConstraint>& constraints) {
  std::lock_guard lock(mutex_);
  for (const auto& c : constraints) {
    LoopCandidate l;
    l.submap = k;
    l.candidate = c.from;
    l.rank = -1;
    l.tracked = l.accepted = true;
    l.reason = "near the pose guess";
    l.T_candidate_submap = c.T_from_to;
    entries_.push_back(l);
  }
}

std::vector<LoopCandidate> LoopLog::entries() const {
  std::lock_guard lock(mutex_);
  return entries_;
}

std::vector<PlaceTiming> PlaceDatabase::timings() const {
  std::lock_guard lock(mutex_);
  return timings_;
}

}  // namespace fdslam::pipeline
