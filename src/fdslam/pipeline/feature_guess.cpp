#include "fdslam/pipeline/feature_guess.hpp"

#include <cmath>

#include "fdslam/core/error.hpp"

namespace fdslam::pipeline {

void FeatureGuessConfig::validate() const {
  if (min_inliers < 3) throw InputError("recovery.min_inliers must be at least 3");
  if (!(inlier_threshold > 0.0) || !std::isfinite(inlier_threshold))
    throw InputError("recovery.inlier_threshold must be positive");
  for (const double v : {check_translation, check_rotation_deg, agree_translation, agree_rotation_deg})
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError("recovery.check_* and recovery.agree_* must be positive");
  if (!(unconfirmed_min_fraction >= 0.0) || unconfirmed_min_fraction > 1.0)
    throw InputError("recovery.unconfirmed_min_fraction must be in [0, 1]");
  if (max_hamming < 1 || max_hamming > 256) throw InputError("recovery.max_hamming must be in [1, 256]");
}

std::optional<Pose> feature_guess(const registration::Keypoints3d& reference,
                                  const registration::Keypoints3d& current, const FeatureGuessConfig& config,
                                  std::size_t* inliers) {
  if (inliers) *inliers = 0;
  if (reference.size() < config.min_inliers || current.size() < config.min_inliers) return std::nullopt;
  registration::MatchConfig match;
  match.max_hamming = config.max_hamming;
  registration::RansacConfig ransac;
  ransac.inlier_threshold = config.inlier_threshold;
  ransac.min_inliers = config.min_inliers;
  const registration::Registration r =
      registration::register_keypoints({{&reference, &current}}, match, ransac);
  if (inliers) *inliers = r.estimate.inliers.size();
  if (!r.estimate.found) return std::nullopt;
  return r.estimate.T_a_b;
}

}  // namespace fdslam::pipeline
