#pragma once
// One SLAM run against its data set's ground truth, as `fdslam run` reports it: ATE, RPE, drift per metre,
// the reconstruction error of its mesh in the ground truth's frame, and the check of a relocalisation or a
// loop against the ground-truth poses of its two keyframes.
#include <optional>
#include <string>
#include <vector>

#include "fdslam/core/triangle_mesh.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/eval/reconstruction_error.hpp"
#include "fdslam/eval/trajectory_error.hpp"
#include "fdslam/io/dataset.hpp"

namespace fdslam::eval {

struct RunEvaluationConfig {
  AteConfig ate;               ///< the ATE's association and alignment
  RpeConfig rpe;               ///< the RPE's spacing (drift per metre has its own: 1 m of path)
  ReconstructionConfig recon;  ///< the mesh's sampling and completeness threshold
};

/// What evaluate_run found; a figure that could not be computed is absent, with why where it matters.
struct RunEvaluation {
  std::optional<AteResult> ate;
  std::string ate_not_computed;  ///< why there is no ATE ("" when there is one)
  std::optional<RpeResult> rpe;
  std::string rpe_not_computed;  ///< why there is no RPE (a sequence shorter than its delta)
  /// The RPE over pairs 1 m of estimated path apart (m and degrees of error per metre); absent for a path
  /// shorter than that.
  std::optional<RpeResult> drift_per_metre;
  /// The mesh, carried into the ground truth's frame by the ATE's alignment, against the ground-truth mesh.
  std::optional<ReconstructionResult> reconstruction;
};

/// The ground-truth poses of `frames` (those that have one), stamped as the data set stamps them.
std::vector<io::StampedPose> ground_truth_of(const io::Dataset& dataset,
                                             const std::vector<std::size_t>& frames);

/// ATE and RPE of `trajectory` against `groundtruth`, drift per metre, and, with a non-empty `mesh` and a
/// `groundtruth_mesh`, the reconstruction error. A trajectory of fewer than 3 poses, or one whose stamps
/// match fewer than 3 ground-truth poses, has no figures (ate_not_computed says why). Throws InputError
/// only for a bad ground-truth mesh (evaluate_reconstruction).
RunEvaluation evaluate_run(const std::vector<io::StampedPose>& groundtruth,
                           const std::vector<io::StampedPose>& trajectory, const TriangleMesh& mesh,
                           const TriangleMesh* groundtruth_mesh, const RunEvaluationConfig& config = {});

/// When an estimated relative pose between two keyframes counts as wrong.
struct MatchCheckConfig {
  double max_translation = 0.1;   ///< m; off by more: wrong
  double max_rotation_deg = 5.0;  ///< degrees; off by more: wrong
};

/// How far an estimated relative pose is from the ground truth's.
struct MatchError {
  double translation = 0.0;   ///< m
  double rotation_deg = 0.0;  ///< degrees
  bool wrong = false;         ///< beyond either bound of MatchCheckConfig
};

/// `T_target_source`, an estimate of T_world_target^-1 T_world_source, against the ground truth.
MatchError check_match(const Pose& T_world_target, const Pose& T_world_source, const Pose& T_target_source,
                       const MatchCheckConfig& config = {});

}  // namespace fdslam::eval
