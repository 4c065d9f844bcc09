#include "fdslam/registration/ransac.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <random>

#include "fdslam/registration/registration_fields.hpp"

namespace fdslam::registration {

namespace {

/// Rigid motions keep distances: reject samples whose sides differ too much between the two frames, or
/// that are too small to fix a rotation.
bool sample_is_consistent(const Correspondences& c, const std::array<std::size_t, 3>& s,
                          const RansacConfig& config) {
  for (int i = 0; i < 3; ++i) {
    const std::size_t p = s[i], q = s[(i + 1) % 3];
    const double da = (c.p_a[p] - c.p_a[q]).norm(), db = (c.p_b[p] - c.p_b[q]).norm();
    if (da < config.min_sample_spread || db < config.min_sample_spread) return false;
    if (std::min(da, db) < config.edge_length_ratio * std::max(da, db)) return false;
  }
  // Nearly collinear samples leave the rotation about their line free.
  const Vec3 e1 = c.p_a[s[1]] - c.p_a[s[0]], e2 = c.p_a[s[2]] - c.p_a[s[0]];
  return e1.cross(e2).norm() > config.min_sample_spread * config.min_sample_spread;
}

std::vector<std::size_t> inliers_of(const Correspondences& c, const Pose& T_a_b, double threshold) {
  std::vector<std::size_t> in;
  const double t2 = threshold * threshold;
  for (std::size_t i = 0; i < c.size(); ++i)
    if ((T_a_b * c.p_b[i] - c.p_a[i]).squaredNorm() < t2) in.push_back(i);
  return in;
}

/// Samples needed to draw one all-inlier triple with probability `confidence` at inlier ratio w.
double needed_iterations(double w, double confidence) {
  const double w3 = w * w * w;
  if (w3 >= 1.0 - 1e-12) return 1.0;
  if (w3 <= 0.0) return 1e18;
  return std::log(1.0 - confidence) / std::log(1.0 - w3);
}

}  // namespace

void Correspondences::append(const Correspondences& other) {
  p_a.insert(p_a.end(), other.p_a.begin(), other.p_a.end());
  p_b.insert(p_b.end(), other.p_b.begin(), other.p_b.end());
}

void RansacConfig::validate(const std::string& what) const {
  validate_fields(what, *this);
}

Pose fit_rigid(const Correspondences& c, const std::vector<std::size_t>& indices) {
  assert(indices.size() >= 3);
  Eigen::Matrix3Xd a(3, indices.size()), b(3, indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) {
    a.col(Eigen::Index(k)) = c.p_a[indices[k]];
    b.col(Eigen::Index(k)) = c.p_b[indices[k]];
  }
  Pose T = Pose::Identity();
  T.matrix() = Eigen::umeyama(b, a, false);  // maps b onto a
  return T;
}

RigidEstimate estimate_rigid_ransac(const Correspondences& c, const RansacConfig& config) {
  config.validate("ransac");
  assert(c.p_a.size() == c.p_b.size());
  RigidEstimate best;
  if (c.size() < 3) return best;
  std::mt19937_64 rng(config.seed);
  std::uniform_int_distribution<std::size_t> pick(0, c.size() - 1);
  double limit = config.max_iterations;  // lowered as better samples are found, never raised
  std::vector<std::size_t> best_inliers;
  Pose best_T = Pose::Identity();
  int it = 0;
  for (; it < limit; ++it) {
    std::array<std::size_t, 3> s{pick(rng), pick(rng), pick(rng)};
    if (s[0] == s[1] || s[1] == s[2] || s[0] == s[2] || !sample_is_consistent(c, s, config)) continue;
    const Pose T = fit_rigid(c, {s[0], s[1], s[2]});
    std::vector<std::size_t> in = inliers_of(c, T, config.inlier_threshold);
    if (in.size() <= best_inliers.size()) continue;
    best_inliers = std::move(in);
    best_T = T;
    limit = std::min<double>(config.max_iterations,
                             needed_iterations(double(best_inliers.size()) / c.size(), config.confidence));
  }
  best.iterations = it;
  if (best_inliers.size() < std::max<std::size_t>(3, config.min_inliers)) return best;
  // Refit to the inliers while that finds more of them.
  for (int round = 0; round < 10; ++round) {
    const Pose T = fit_rigid(c, best_inliers);
    std::vector<std::size_t> in = inliers_of(c, T, config.inlier_threshold);
    if (in.size() < best_inliers.size()) break;
    const bool grew = in.size() > best_inliers.size();
    best_T = T;
    best_inliers = std::move(in);
    if (!grew) break;
  }
  best.found = true;
  best.T_a_b = best_T;
  best.inliers = std::move(best_inliers);
  return best;
}

}  // namespace fdslam::registration
