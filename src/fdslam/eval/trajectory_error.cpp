#include "fdslam/eval/trajectory_error.hpp"

#include <cmath>
#include <sstream>

#include "fdslam/core/error.hpp"
#include "fdslam/core/name_table.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/io/association.hpp"

namespace fdslam::eval {
namespace {

std::vector<double> stamps_of(const std::vector<io::StampedPose>& poses) {
  std::vector<double> stamps;
  stamps.reserve(poses.size());
  for (const auto& p : poses) stamps.push_back(p.timestamp);
  return stamps;
}

// evaluate_rpe.py find_closest_index: a bisection that keeps the closest element it visits. It is not
// always the true nearest neighbour; it is reproduced as is so that pairs match the official script.
std::size_t find_closest_index(const std::vector<double>& L, double t) {
  std::size_t beginning = 0, end = L.size(), best = 0;
  double difference = std::abs(L[0] - t);
  while (beginning < end) {
    const std::size_t middle = (end + beginning) / 2;
    if (std::abs(L[middle] - t) < difference) {
      difference = std::abs(L[middle] - t);
      best = middle;
    }
    if (t == L[middle]) return middle;
    if (L[middle] < t)
      beginning = middle + 1;
    else
      end = middle;
  }
  return best;
}

// Index along the estimate in which `delta` is measured (evaluate_rpe.py's index_est).
std::vector<double> delta_index(const std::vector<io::StampedPose>& est, DeltaUnit unit) {
  std::vector<double> index(est.size());
  if (unit == DeltaUnit::Seconds) return stamps_of(est);
  if (unit == DeltaUnit::Frames) {
    for (std::size_t i = 0; i < est.size(); ++i) index[i] = static_cast<double>(i);
    return index;
  }
  index[0] = 0.0;  // Metres: distance travelled along the estimate
  for (std::size_t i = 1; i < est.size(); ++i)
    index[i] =
        index[i - 1] + (est[i - 1].T_world_camera.inverse() * est[i].T_world_camera).translation().norm();
  return index;
}

}  // namespace

AteResult evaluate_ate(const std::vector<io::StampedPose>& groundtruth,
                       const std::vector<io::StampedPose>& estimate, const AteConfig& config) {
  const auto matches = io::associate_timestamps(stamps_of(groundtruth), stamps_of(estimate),
                                                config.max_time_difference, config.offset);
  if (matches.size() < 3)
    throw InputError("ATE: only " + std::to_string(matches.size()) + " timestamp pairs match within " +
                     std::to_string(config.max_time_difference) + " s (need 3); are these the right files?");
  std::vector<Vec3> model, data;
  AteResult result;
  for (const auto& [i_gt, i_est] : matches) {
    data.push_back(groundtruth[i_gt].T_world_camera.translation());
    model.push_back(config.scale * estimate[i_est].T_world_camera.translation());
    result.timestamps.push_back(estimate[i_est].timestamp);
  }
  result.T_groundtruth_estimate = align_points(model, data, config.estimate_scale);
  for (std::size_t k = 0; k < model.size(); ++k)
    result.errors.push_back((result.T_groundtruth_estimate.apply(model[k]) - data[k]).norm());
  result.translation = compute_stats(result.errors);
  return result;
}

RpeResult evaluate_rpe(const std::vector<io::StampedPose>& groundtruth,
                       const std::vector<io::StampedPose>& estimate, const RpeConfig& config) {
  if (groundtruth.size() < 2 || estimate.size() < 2)
    throw InputError("RPE: each trajectory needs at least 2 poses");
  const std::vector<double> stamps_gt = stamps_of(groundtruth);
  const std::vector<double> stamps_est = stamps_of(estimate);
  const std::vector<double> index_est = delta_index(estimate, config.unit);
  // No pair can span the delta. In seconds or frames evaluate_rpe.py then pairs every pose with the last one
  // and drops them all; along a path that does not move (metres, all indices 0) its bisection pairs
  // everything with the first pose instead, and reports an error of nothing.
  if (index_est.back() - index_est.front() < config.delta) {
    std::ostringstream what;
    what << "RPE: the estimate spans " << index_est.back() - index_est.front() << " "
         << to_string(config.unit) << ", less than the delta of " << config.delta << " "
         << to_string(config.unit);
    throw InputError(what.str());
  }

  std::vector<double> gt_steps;
  for (std::size_t i = 1; i < stamps_gt.size(); ++i) gt_steps.push_back(stamps_gt[i] - stamps_gt[i - 1]);
  const double gt_max_time_difference = 2.0 * median(gt_steps);

  std::vector<double> trans_errors, rot_errors;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const std::size_t j = find_closest_index(index_est, index_est[i] + config.delta);
    if (j == estimate.size() - 1) continue;  // as evaluate_rpe.py: a pair ending on the last pose is dropped
    const double t_est0 = stamps_est[i] + config.offset, t_est1 = stamps_est[j] + config.offset;
    const std::size_t g0 = find_closest_index(stamps_gt, t_est0);
    const std::size_t g1 = find_closest_index(stamps_gt, t_est1);
    if (std::abs(stamps_gt[g0] - t_est0) > gt_max_time_difference ||
        std::abs(stamps_gt[g1] - t_est1) > gt_max_time_difference)
      continue;
    // evaluate_rpe.py: ominus(a, b) = a^-1 * b, motions as ominus(P_1, P_0), error = ominus(scaled est, gt).
    Pose motion_est = estimate[j].T_world_camera.inverse() * estimate[i].T_world_camera;
    motion_est.translation() *= config.scale;
    const Pose motion_gt = groundtruth[g1].T_world_camera.inverse() * groundtruth[g0].T_world_camera;
    const Pose error = motion_est.inverse() * motion_gt;
    trans_errors.push_back(error.translation().norm());
    rot_errors.push_back(rotation_angle(error.linear()));
  }
  if (trans_errors.size() < 2)
    throw InputError("RPE: only " + std::to_string(trans_errors.size()) +
                     " pose pairs match the ground truth in time (need 2); are these the right files?");
  return {compute_stats(std::move(trans_errors)), compute_stats(std::move(rot_errors))};
}

namespace {
constexpr NameTable<DeltaUnit, 3> kDeltaUnitNames{
    {{DeltaUnit::Seconds, "s"}, {DeltaUnit::Frames, "f"}, {DeltaUnit::Metres, "m"}}};
}  // namespace

std::string to_string(DeltaUnit unit) {
  return name_of(kDeltaUnitNames, unit);
}

DeltaUnit parse_delta_unit(const std::string& name) {
  return value_of(kDeltaUnitNames, name, "delta unit");
}

}  // namespace fdslam::eval
