#include "fdslam/eval/run_evaluation.hpp"

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"

namespace fdslam::eval {

std::vector<io::StampedPose> ground_truth_of(const io::Dataset& dataset,
                                             const std::vector<std::size_t>& frames) {
  std::vector<io::StampedPose> groundtruth;
  for (const std::size_t i : frames)
    if (const auto T = dataset.ground_truth(i)) groundtruth.push_back({dataset.timestamp(i), *T});
  return groundtruth;
}

RunEvaluation evaluate_run(const std::vector<io::StampedPose>& groundtruth,
                           const std::vector<io::StampedPose>& trajectory, const TriangleMesh& mesh,
                           const TriangleMesh* groundtruth_mesh, const RunEvaluationConfig& config) {
  RunEvaluation result;
  if (trajectory.size() < 3) {  // evaluate_ate's own message would blame the files
    result.ate_not_computed = "only " + std::to_string(trajectory.size()) + " frames have a pose (need 3)";
    return result;
  }
  try {
    result.ate = evaluate_ate(groundtruth, trajectory, config.ate);
  } catch (const InputError& e) {  // too few known poses: the run stands, without an ATE
    result.ate_not_computed = e.what();
    return result;
  }
  try {
    result.rpe = evaluate_rpe(groundtruth, trajectory, config.rpe);
  } catch (const InputError& e) {
    result.rpe_not_computed = e.what();
  }
  RpeConfig per_metre;  // evaluate_rpe.py --delta 1 --delta_unit m: metres (and degrees) of error per metre
  per_metre.delta = 1.0;
  per_metre.unit = DeltaUnit::Metres;
  try {
    result.drift_per_metre = evaluate_rpe(groundtruth, trajectory, per_metre);
  } catch (const InputError&) {  // a path shorter than 1 m
  }
  if (!mesh.vertices.empty() && groundtruth_mesh)
    result.reconstruction = evaluate_reconstruction(aligned(mesh, result.ate->T_groundtruth_estimate),
                                                    *groundtruth_mesh, config.recon);
  return result;
}

MatchError check_match(const Pose& T_world_target, const Pose& T_world_source, const Pose& T_target_source,
                       const MatchCheckConfig& config) {
  const PoseError e = pose_error(T_world_target.inverse() * T_world_source, T_target_source);
  return {e.translation, e.rotation_deg,
          e.translation > config.max_translation || e.rotation_deg > config.max_rotation_deg};
}

}  // namespace fdslam::eval
