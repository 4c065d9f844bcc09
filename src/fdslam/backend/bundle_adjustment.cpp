#include "fdslam/backend/bundle_adjustment.hpp"

#include <algorithm>
#include <utility>

#include "fdslam/backend/ceres_problem.hpp"
#include "fdslam/core/timer.hpp"

namespace fdslam::backend {
namespace {

/// Adds one Ceres solve to the summary; false when it did not end usably.
bool record(const ceres::Solver::Summary& s, BaSummary& out) {
  out.iterations += s.num_successful_steps + s.num_unsuccessful_steps;
  out.final_cost = s.final_cost;
  out.report = s.BriefReport();
  return s.IsSolutionUsable();
}

int count_unconstrained(const BaProblem& p, const std::vector<bool>& active) {
  const std::vector<PointRole> roles = point_roles(p, active);
  int n = 0;
  for (std::size_t i = 0; i < roles.size(); ++i)
    n += roles[i] == PointRole::Skipped && (p.point_fixed.empty() || !p.point_fixed[i]) ? 1 : 0;
  return n;
}

bool cancelled(const std::atomic<bool>* cancel) {
  return cancel != nullptr && cancel->load();
}

/// Pass 1 (robust) over every observation in front of its camera, then pass 2 without the chi2 outliers
/// found at the end of pass 1 (ORB-SLAM2's local BA). Returns the observations the last pass used.
std::vector<bool> run_passes(const BaProblem& p, const BaConfig& c, const std::atomic<bool>* cancel,
                             BaState& state, BaSummary& out) {
  std::vector<bool> active = classify(p, c, state, false);
  const ceres::Solver::Summary first = solve_once(p, c, active, c.max_iterations, state, cancel);
  out.initial_cost = first.initial_cost;
  out.usable = record(first, out);
  if (out.usable && c.refine_iterations > 0 && !cancelled(cancel)) {
    active = classify(p, c, state, true);
    out.usable = record(solve_once(p, c, active, c.refine_iterations, state, cancel), out);
  }
  out.cancelled = cancelled(cancel);
  out.usable = out.usable && !out.cancelled;
  return active;
}

}  // namespace

BaSummary solve(BaProblem& problem, const BaConfig& config, const std::atomic<bool>* cancel) {
  const Stopwatch watch;
  config.validate();
  validate(problem);
  BaSummary out;
  BaState state = make_state(problem);
  const std::vector<bool> used = run_passes(problem, config, cancel, state, out);
  if (out.usable) write_back(state, problem);
  out.unconstrained_points = count_unconstrained(problem, used);
  const BaState final_state = out.usable ? std::move(state) : make_state(problem);
  out.observation_inlier = classify(problem, config, final_state, true);
  out.outliers =
      static_cast<int>(std::count(out.observation_inlier.begin(), out.observation_inlier.end(), false));
  const WhitenedRms rms = whitened_rms(problem, config, final_state, out.observation_inlier);
  out.rms_pixel_whitened = rms.pixel;
  out.rms_depth_whitened = rms.depth;
  out.solve_ms = watch.elapsed_ms();
  return out;
}

}  // namespace fdslam::backend
