#pragma once
// Bundle-adjustment problems cut from the feature map: the local window at a new keyframe (ORB-SLAM2's
// local BA) or all keyframes (global BA, for loop closures), with the dense odometry's relative poses.
#include <vector>

#include "fdslam/backend/bundle_adjustment.hpp"
#include "fdslam/features/feature_map.hpp"

namespace fdslam::backend {

/// A BaProblem over the feature map plus the mapping back to it.
struct MapProblem {
  BaProblem problem;
  std::vector<int> keyframe_ids;  ///< feature-map keyframe of each problem keyframe
  std::vector<int> point_ids;     ///< feature-map point of each problem point
  std::vector<int> observation_point_ids, observation_keyframe_ids;  ///< per problem observation
};

/// Keyframes [first_variable, end) are free (keyframe 0 is always fixed: the gauge); keyframes before
/// first_variable that observe the window's points enter fixed. Points: every live point observed by a
/// free keyframe and seen by at least two keyframes. `odometry`: relative poses between keyframes (ids in
/// the feature map); those touching a free keyframe enter. first_variable = 1 gives global BA. Each
/// observation's sigma_px is its keypoint's times `feature_sigma_scale` (SparseBackendConfig).
MapProblem make_problem(const features::FeatureMap& map, const std::vector<RelativePoseConstraint>& odometry,
                        int first_variable, double feature_sigma_scale);

/// Writes the optimised poses and points back and unlinks the observations the solve flagged as outliers.
void apply_solution(const MapProblem& solved, const BaSummary& summary, features::FeatureMap& map);

}  // namespace fdslam::backend
