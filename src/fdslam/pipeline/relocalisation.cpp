#include "fdslam/pipeline/relocalisation.hpp"

#include <algorithm>

#include "fdslam/core/se3.hpp"
#include "fdslam/pipeline/pipeline_fields.hpp"

namespace fdslam::pipeline {

void RelocalisationConfig::validate() const {
  validate_fields("relocalisation", *this);
}

std::optional<Relocalisation> relocalise_frame(const registration::Keypoints3d& frame_orb,
                                               const odometry::FramePyramid& frame,
                                               const std::vector<RelocalisationTarget>& targets,
                                               const AlignmentVerifier& verifier,
                                               const FeatureGuessConfig& features,
                                               const RelocalisationConfig& config) {
  FeatureGuessConfig f = features;
  f.min_inliers = config.min_inliers;
  struct Candidate {
    std::size_t target = 0, inliers = 0;
    Pose T_submap_camera;
  };
  std::vector<Candidate> candidates;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    std::size_t inliers = 0;
    if (const auto T_view_camera = feature_guess(*targets[t].view_orb, frame_orb, f, &inliers))
      candidates.push_back({t, inliers, targets[t].T_submap_view * *T_view_camera});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.inliers > b.inliers; });
  if (candidates.size() > std::size_t(config.verify_candidates)) candidates.resize(config.verify_candidates);
  std::optional<Relocalisation> best;
  SurfaceImage model;
  for (const Candidate& c : candidates) {
    const RelocalisationTarget& target = targets[c.target];
    const AlignmentCheck check =
        verifier.verify_alignment(*target.volume, c.T_submap_camera, frame, model, {target.keyframe, nullptr});
    if (!check.accepted || !verifier.unlinked_failure(check.scores).empty()) continue;
    if (best && best->inlier_fraction >= check.inlier_fraction) continue;
    best = Relocalisation{target.submap, check.T_target_view, c.inliers, check.inlier_fraction, check.scores};
  }
  return best;
}

}  // namespace fdslam::pipeline
