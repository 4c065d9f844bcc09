#include "fdslam/pipeline/feature_guess.hpp"

#include "fdslam/pipeline/pipeline_fields.hpp"

namespace fdslam::pipeline {

void FeatureGuessConfig::validate() const {
  validate_fields("recovery", *this);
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
