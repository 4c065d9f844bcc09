#pragma once
// Text and JSON renderings of evaluation results (the formats scripts and people read).
#include <string>

#include <nlohmann/json.hpp>

#include "fdslam/eval/reconstruction_error.hpp"
#include "fdslam/eval/reloc_protocol.hpp"
#include "fdslam/eval/stats.hpp"
#include "fdslam/eval/trajectory_error.hpp"

namespace fdslam::session {

nlohmann::json to_json(const eval::ErrorStats& stats, double factor = 1.0);
nlohmann::json to_json(const eval::AteResult& ate);
nlohmann::json to_json(const eval::RpeResult& rpe);
nlohmann::json to_json(const eval::ReconstructionResult& recon);
/// One method's figures of the relocalisation benchmark (the names scripts read: success_rate, trans_rmse,
/// rot_rmse_deg, ms_per_pair).
nlohmann::json to_json(const eval::MethodSummary& summary);

/// Lines "  rmse  0.013473 unit" etc., values multiplied by `factor`.
std::string format_stats(const eval::ErrorStats& stats, const std::string& unit, double factor = 1.0);

}  // namespace fdslam::session
