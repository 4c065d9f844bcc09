#include "fdslam/session/eval_json.hpp"

#include <cmath>
#include <cstdio>

namespace fdslam::session {

nlohmann::json to_json(const eval::ErrorStats& s, double f) {
  return {{"count", s.count}, {"rmse", s.rmse * f}, {"mean", s.mean * f}, {"median", s.median * f},
          {"std", s.std * f}, {"min", s.min * f},   {"max", s.max * f}};
}

nlohmann::json to_json(const eval::AteResult& ate) {
  const auto& a = ate.T_groundtruth_estimate;
  return {{"pairs", ate.translation.count},
          {"translation_m", to_json(ate.translation)},
          {"rmse", ate.translation.rmse},
          {"alignment",
           {{"scale", a.scale},
            {"rotation", {a.R.row(0).eval(), a.R.row(1).eval(), a.R.row(2).eval()}},
            {"translation", {a.t.x(), a.t.y(), a.t.z()}}}}};
}

nlohmann::json to_json(const eval::RpeResult& rpe) {
  return {{"pairs", rpe.translation.count},
          {"translation_m", to_json(rpe.translation)},
          {"rotation_deg", to_json(rpe.rotation, 180.0 / M_PI)},
          {"rmse", rpe.translation.rmse},
          {"rotation_rmse_deg", rpe.rotation.rmse * 180.0 / M_PI}};
}

nlohmann::json to_json(const eval::ReconstructionResult& r) {
  return {{"accuracy_m", to_json(r.accuracy)},
          {"coverage_m", to_json(r.coverage)},
          {"mean", r.accuracy.mean},
          {"completeness", r.completeness}};
}

std::string format_stats(const eval::ErrorStats& s, const std::string& unit, double f) {
  std::string out;
  char line[128];
  const std::pair<const char*, double> rows[] = {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
                                                 {"std", s.std},   {"min", s.min},   {"max", s.max}};
  for (const auto& [name, value] : rows) {
    std::snprintf(line, sizeof(line), "  %-7s %.6f %s\n", name, value * f, unit.c_str());
    out += line;
  }
  return out;
}

nlohmann::json to_json(const eval::MethodSummary& s) {
  return {{"pairs", s.pairs},
          {"estimated", s.estimated},
          {"success_rate", s.success_rate},
          {"trans_rmse", s.trans_rmse},
          {"rot_rmse_deg", s.rot_rmse_deg},
          {"ms_per_pair", s.ms_per_pair},
          {"median_inliers", s.median_inliers}};
}

}  // namespace fdslam::session
