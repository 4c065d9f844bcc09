#pragma once
// The pieces of solve() (bundle_adjustment.cpp): a working copy of the variables, the chi2 test of the
// observations and one Ceres solve over a chosen set of observations.
#include <atomic>
#include <vector>

#include <ceres/solver.h>

#include "fdslam/backend/bundle_adjustment.hpp"
#include "fdslam/backend/pose_block.hpp"

namespace fdslam::backend {

/// The variables while solve() runs; written back to the BaProblem only when the result is usable.
struct BaState {
  std::vector<PoseBlock> poses;  ///< T_keyframe_world blocks (pose_block.hpp)
  std::vector<Eigen::Vector3d> points;
};
BaState make_state(const BaProblem& problem);
void write_back(const BaState& state, BaProblem& problem);

/// Per observation: in front of the camera at `state` and, with `chi2_test`, whitened squared error within
/// chi2_outlier_mono / chi2_outlier_rgbd.
std::vector<bool> classify(const BaProblem& problem, const BaConfig& config, const BaState& state,
                           bool chi2_test);

/// Root mean square of the whitened residuals over the observations in `use`: the (u, v) rows and the depth
/// rows separately (each ~1 when the sigmas describe the errors).
struct WhitenedRms {
  double pixel = 0.0, depth = 0.0;
};
WhitenedRms whitened_rms(const BaProblem& problem, const BaConfig& config, const BaState& state,
                         const std::vector<bool>& use);

/// What a point is in one solve, given the observations it keeps: Free when it is not fixed and they
/// determine it (one RGB-D or two mono observations), Constant when fixed, else Skipped (no residuals).
enum class PointRole { Skipped, Constant, Free };
std::vector<PointRole> point_roles(const BaProblem& problem, const std::vector<bool>& active);

/// One Levenberg-Marquardt solve of Eq. (1) over the `active` observations (and all relative poses),
/// updating `state`. Empty problems return a default summary with termination CONVERGENCE.
ceres::Solver::Summary solve_once(const BaProblem& problem, const BaConfig& config,
                                  const std::vector<bool>& active, int iterations, BaState& state,
                                  const std::atomic<bool>* cancel);

}  // namespace fdslam::backend
