#include "fdslam/backend/ceres_problem.hpp"

#include <cassert>
#include <cmath>
#include <memory>

#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include "fdslam/backend/cost_functions.hpp"

namespace fdslam::backend {
namespace {

/// Stops the solver when the caller's flag is set.
class CancelCallback final : public ceres::IterationCallback {
 public:
  explicit CancelCallback(const std::atomic<bool>* cancel) : cancel_(cancel) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    const bool stop = cancel_ != nullptr && cancel_->load(std::memory_order_relaxed);
    return stop ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::atomic<bool>* cancel_;
};

/// A Ceres problem over BaState's memory; owns the cost functions, not the manifold and losses.
struct CeresProblem {
  ceres::Problem problem;
  std::unique_ptr<ceres::Manifold> pose_manifold = make_pose_manifold();
  ceres::HuberLoss huber_mono, huber_rgbd;
  std::shared_ptr<ceres::ParameterBlockOrdering> ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  int free_keyframes = 0, free_points = 0;

  static ceres::Problem::Options options() {
    ceres::Problem::Options o;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }
  explicit CeresProblem(const BaConfig& c)
      : problem(options()), huber_mono(c.huber_mono), huber_rgbd(c.huber_rgbd) {}

  /// Adds keyframe k's block the first time it is used (Schur group 1; constant when fixed).
  double* pose(const BaProblem& p, BaState& s, int k) {
    double* block = s.poses[k].data();
    if (problem.HasParameterBlock(block)) return block;
    problem.AddParameterBlock(block, 7, pose_manifold.get());
    ordering->AddElementToGroup(block, 1);
    if (p.keyframe_fixed[k]) problem.SetParameterBlockConstant(block);
    free_keyframes += p.keyframe_fixed[k] ? 0 : 1;
    return block;
  }
  /// Adds point i's block the first time it is used (Schur group 0, eliminated first).
  double* point(BaState& s, int i, PointRole role) {
    double* block = s.points[i].data();
    if (problem.HasParameterBlock(block)) return block;
    problem.AddParameterBlock(block, 3);
    ordering->AddElementToGroup(block, 0);
    if (role == PointRole::Constant) problem.SetParameterBlockConstant(block);
    free_points += role == PointRole::Free ? 1 : 0;
    return block;
  }
};

void add_observations(const BaProblem& p, const BaConfig& c, const std::vector<bool>& active, BaState& s,
                      CeresProblem& cp) {
  const std::vector<PointRole> roles = point_roles(p, active);
  for (std::size_t i = 0; i < p.observations.size(); ++i) {
    const Observation& o = p.observations[i];
    if (!active[i] || roles[o.point] == PointRole::Skipped) continue;
    ceres::LossFunction* loss = o.has_depth() ? &cp.huber_rgbd : &cp.huber_mono;
    cp.problem.AddResidualBlock(make_reprojection_cost(p.camera, o, c), loss, cp.pose(p, s, o.keyframe),
                                cp.point(s, o.point, roles[o.point]));
  }
}

void add_relative_poses(const BaProblem& p, BaState& s, CeresProblem& cp) {
  for (const RelativePoseConstraint& r : p.relative_poses) {
    if (p.keyframe_fixed[r.from] && p.keyframe_fixed[r.to]) continue;  // nothing to move
    ceres::LossFunction* loss = r.robust_scale > 0.0 ? new ceres::CauchyLoss(r.robust_scale) : nullptr;
    cp.problem.AddResidualBlock(make_relative_pose_cost(r), loss, cp.pose(p, s, r.from), cp.pose(p, s, r.to));
  }
}

/// Dense Schur for local BA sizes, sparse Schur beyond (or iterative when no sparse library is built in);
/// without free points nothing is eliminated: dense QR.
void choose_linear_solver(const BaConfig& c, CeresProblem& cp, ceres::Solver::Options& o) {
  if (cp.free_points == 0) {
    o.linear_solver_type = ceres::DENSE_QR;
    return;
  }
  o.linear_solver_ordering = cp.ordering;
  if (cp.free_keyframes <= c.dense_schur_max_keyframes)
    o.linear_solver_type = ceres::DENSE_SCHUR;
  else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(o.sparse_linear_algebra_library_type))
    o.linear_solver_type = ceres::SPARSE_SCHUR;
  else
    o.linear_solver_type = ceres::ITERATIVE_SCHUR;
}

}  // namespace

BaState make_state(const BaProblem& p) {
  BaState s;
  s.poses.reserve(p.T_world_keyframe.size());
  for (const Pose& T : p.T_world_keyframe) s.poses.push_back(to_block(T));
  s.points = p.p_world;
  return s;
}

void write_back(const BaState& s, BaProblem& p) {
  assert(s.poses.size() == p.T_world_keyframe.size() && s.points.size() == p.p_world.size());
  for (std::size_t k = 0; k < s.poses.size(); ++k)  // untouched blocks keep their pose bit for bit
    if (!p.keyframe_fixed[k] && s.poses[k] != to_block(p.T_world_keyframe[k]))
      p.T_world_keyframe[k] = from_block(s.poses[k]);
  p.p_world = s.points;
}

namespace {

/// Whitened residual of observation i at state s (depth row 0 for mono); false behind the camera.
bool whitened_residual(const BaProblem& p, const BaConfig& c, const BaState& s, std::size_t i, double r[3]) {
  const Observation& o = p.observations[i];
  const std::unique_ptr<ceres::CostFunction> cost(make_reprojection_cost(p.camera, o, c));
  const double* params[2] = {s.poses[o.keyframe].data(), s.points[o.point].data()};
  r[0] = r[1] = r[2] = 0.0;
  return cost->Evaluate(params, r, nullptr);
}

}  // namespace

std::vector<bool> classify(const BaProblem& p, const BaConfig& c, const BaState& s, bool chi2_test) {
  std::vector<bool> inlier(p.observations.size());
  for (std::size_t i = 0; i < p.observations.size(); ++i) {
    const Observation& o = p.observations[i];
    double r[3];
    const bool in_front = whitened_residual(p, c, s, i, r);
    const double chi2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    const double limit = o.has_depth() ? c.chi2_outlier_rgbd : c.chi2_outlier_mono;
    inlier[i] = in_front && (!chi2_test || chi2 <= limit);
  }
  return inlier;
}

WhitenedRms whitened_rms(const BaProblem& p, const BaConfig& c, const BaState& s,
                         const std::vector<bool>& use) {
  double sum_pixel = 0.0, sum_depth = 0.0;
  int n_pixel = 0, n_depth = 0;
  for (std::size_t i = 0; i < p.observations.size(); ++i) {
    double r[3];
    if (!use[i] || !whitened_residual(p, c, s, i, r)) continue;
    sum_pixel += r[0] * r[0] + r[1] * r[1];
    n_pixel += 2;
    if (p.observations[i].has_depth()) {
      sum_depth += r[2] * r[2];
      ++n_depth;
    }
  }
  WhitenedRms out;
  if (n_pixel) out.pixel = std::sqrt(sum_pixel / n_pixel);
  if (n_depth) out.depth = std::sqrt(sum_depth / n_depth);
  return out;
}

std::vector<PointRole> point_roles(const BaProblem& p, const std::vector<bool>& active) {
  std::vector<int> mono(p.p_world.size(), 0), rgbd(p.p_world.size(), 0);
  for (std::size_t i = 0; i < p.observations.size(); ++i) {
    if (!active[i]) continue;
    const Observation& o = p.observations[i];
    ++(o.has_depth() ? rgbd : mono)[o.point];
  }
  std::vector<PointRole> roles(p.p_world.size(), PointRole::Skipped);
  for (std::size_t i = 0; i < roles.size(); ++i) {
    const bool observed = rgbd[i] + mono[i] > 0;
    if (!p.point_fixed.empty() && p.point_fixed[i])
      roles[i] = observed ? PointRole::Constant : PointRole::Skipped;
    else if (rgbd[i] >= 1 || mono[i] >= 2)
      roles[i] = PointRole::Free;
  }
  return roles;
}

ceres::Solver::Summary solve_once(const BaProblem& p, const BaConfig& c, const std::vector<bool>& active,
                                  int iterations, BaState& s, const std::atomic<bool>* cancel) {
  CeresProblem cp(c);
  add_observations(p, c, active, s, cp);
  add_relative_poses(p, s, cp);
  ceres::Solver::Summary summary;
  if (cp.problem.NumResidualBlocks() == 0) {
    summary.termination_type = ceres::CONVERGENCE;
    return summary;
  }
  ceres::Solver::Options o;
  choose_linear_solver(c, cp, o);
  o.max_num_iterations = iterations;
  o.num_threads = c.num_threads;
  o.logging_type = ceres::SILENT;
  CancelCallback callback(cancel);
  o.callbacks.push_back(&callback);
  ceres::Solve(o, &cp.problem, &summary);
  return summary;
}

}  // namespace fdslam::backend
