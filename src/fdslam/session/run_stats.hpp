#pragma once
// stats.json of a run: the pipeline's figures, the back-end's, and the evaluation's, as JSON.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "fdslam/eval/run_evaluation.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/pipeline/system.hpp"

namespace fdslam::session {

/// The sub-maps never relocalised into the map (their frames are left out of the outputs).
std::size_t unanchored_submaps(const pipeline::System& system);

/// The run's figures after its last frame: frames, sub-maps, lost frames, recovery, relocalisations, loop
/// and relocalisation candidates, fps, per-stage mean and median ms, map memory. `dataset`: the data set
/// as the user named it.
nlohmann::json run_summary(const pipeline::System& system, const std::string& dataset);

/// The back-end's figures: per keyframe and medians (BA time, features, matches, inlier ratio), the global
/// bundle adjustment, errors; `wait_s`: how long the run waited for it at the end.
nlohmann::json backend_json(const pipeline::System& system, double wait_s);

/// Each entry's T_target_submap (stats.json's relocalisations or loop candidates) against the ground truth
/// of its two keyframes: adds gt_distance_m and gt_angle_deg (the true relation of the two keyframes), and
/// where there is an estimate error_m, error_deg and false. Entries that involve sub-maps below `unchecked`
/// (a loaded map of another data set) are left alone. Returns how many accepted entries are wrong.
int check_against_ground_truth(const io::Dataset& dataset, nlohmann::json& entries, int unchecked);

/// The evaluation's figures into `stats`: ate, ate_rmse, rpe, rpe_trans_rmse, drift_per_metre,
/// reconstruction, or ate_not_computed.
void add_evaluation(const eval::RunEvaluation& evaluation, nlohmann::json& stats);

}  // namespace fdslam::session
