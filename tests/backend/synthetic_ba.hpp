#pragma once
// A synthetic bundle-adjustment problem with exact ground truth: keyframes on a circle looking inward at a
// cube of points, noisy pixels and depths, gross outliers, perturbed initial poses and points.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "fdslam/backend/bundle_adjustment.hpp"
#include "fdslam/core/se3.hpp"

namespace fdslam::backend::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;

struct SyntheticOptions {
  int keyframes = 10;
  int points = 500;
  double radius = 2.5;           ///< m, of the keyframe circle
  double point_extent = 1.0;     ///< m, points uniform in [-extent, extent]^3
  double visibility = 0.8;       ///< probability that a point in the image is observed
  double pixel_noise = 0.5;      ///< px std at octave 0 (times 1.2^octave)
  double depth_noise = 1.42e-3;  ///< sigma_z = depth_noise * z^2 (Kinect v1, sim::NoiseModel)
  double rgbd_fraction = 0.7;    ///< observations with depth
  double outlier_fraction = 0.05;
  double pose_noise_t = 0.03;   ///< m, initial translation error of the free keyframes
  double pose_noise_deg = 2.0;  ///< initial rotation error
  double point_noise = 0.03;    ///< m, initial point error
  unsigned seed = 1;
};

struct SyntheticBa {
  BaProblem problem;  ///< perturbed initial values; keyframe 0 fixed at its true pose
  std::vector<Pose> T_world_keyframe_true;
  std::vector<Eigen::Vector3d> p_world_true;
  std::vector<bool> is_outlier;  ///< per observation
};

/// Camera at `centre` looking at `target`, y down as near to world -z as possible.
inline Pose look_at(const Vec3& centre, const Vec3& target) {
  const Vec3 z = (target - centre).normalized();
  const Vec3 down(0.0, 0.0, -1.0);
  const Vec3 y = (down - down.dot(z) * z).normalized();
  Pose T = Pose::Identity();
  T.linear().col(0) = y.cross(z);
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = centre;
  return T;
}

inline Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

/// T * exp(delta) with a random delta of the given sizes.
inline Pose perturb(const Pose& T, double t, double deg, std::mt19937& rng) {
  Pose d = Pose::Identity();
  d.linear() = so3_exp(random_unit(rng) * deg * kDeg);
  d.translation() = random_unit(rng) * t;
  return T * d;
}

class SyntheticBuilder {
 public:
  explicit SyntheticBuilder(const SyntheticOptions& o) : o_(o), rng_(o.seed) {}

  SyntheticBa build() {
    make_truth();
    for (int k = 0; k < o_.keyframes; ++k)
      for (int i = 0; i < o_.points; ++i) maybe_observe(k, i);
    perturb_initial();
    return std::move(out_);
  }

 private:
  void make_truth() {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < o_.keyframes; ++k) {
      const double a = 2.0 * std::numbers::pi * k / o_.keyframes;
      const Vec3 centre(o_.radius * std::cos(a), o_.radius * std::sin(a), 0.3 * u(rng_));
      out_.T_world_keyframe_true.push_back(look_at(centre, Vec3(0.1 * u(rng_), 0.1 * u(rng_), 0.0)));
    }
    for (int i = 0; i < o_.points; ++i)
      out_.p_world_true.push_back(o_.point_extent * Vec3(u(rng_), u(rng_), u(rng_)));
  }

  void maybe_observe(int k, int i) {
    const PinholeCamera& cam = out_.problem.camera;
    const Vec3 p_c = out_.T_world_keyframe_true[k].inverse() * out_.p_world_true[i];
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (p_c.z() < 0.3 || !cam.contains(cam.project(p_c)) || u(rng_) > o_.visibility) return;
    Observation obs{k, i, cam.project(p_c), 0.0,
                    std::pow(1.2, std::uniform_int_distribution<int>(0, 3)(rng_))};
    std::normal_distribution<double> n;
    obs.pixel += o_.pixel_noise * obs.sigma_px * Vec2(n(rng_), n(rng_));
    if (u(rng_) < o_.rgbd_fraction) obs.depth = p_c.z() + o_.depth_noise * p_c.z() * p_c.z() * n(rng_);
    const bool outlier = u(rng_) < o_.outlier_fraction;
    if (outlier) corrupt(obs);
    out_.problem.observations.push_back(obs);
    out_.is_outlier.push_back(outlier);
  }

  /// A wrong match: 15-60 px away, and its depth 0.7-1.3 times off.
  void corrupt(Observation& obs) {
    const double angle = std::uniform_real_distribution<double>(0.0, 2.0 * std::numbers::pi)(rng_);
    const double dist = std::uniform_real_distribution<double>(15.0, 60.0)(rng_);
    obs.pixel += dist * Vec2(std::cos(angle), std::sin(angle));
    if (obs.has_depth()) obs.depth *= std::uniform_real_distribution<double>(0.7, 1.3)(rng_);
  }

  void perturb_initial() {
    BaProblem& p = out_.problem;
    for (int k = 0; k < o_.keyframes; ++k) {
      const Pose& T = out_.T_world_keyframe_true[k];
      p.T_world_keyframe.push_back(k == 0 ? T : perturb(T, o_.pose_noise_t, o_.pose_noise_deg, rng_));
      p.keyframe_fixed.push_back(k == 0);
    }
    for (const Vec3& x : out_.p_world_true) p.p_world.push_back(x + o_.point_noise * random_unit(rng_));
  }

  SyntheticOptions o_;
  std::mt19937 rng_;
  SyntheticBa out_;
};

inline SyntheticBa make_synthetic(const SyntheticOptions& options = {}) {
  return SyntheticBuilder(options).build();
}

using fdslam::pose_error;  // translation (m) and rotation (deg) of a^-1 b (core/se3.hpp)
using fdslam::PoseError;

/// The largest pose error over the keyframes and the median point error against the truth.
struct Accuracy {
  PoseError worst_pose;
  double median_point = 0.0;
};
inline Accuracy accuracy(const SyntheticBa& s) {
  Accuracy a;
  for (std::size_t k = 0; k < s.T_world_keyframe_true.size(); ++k) {
    const PoseError e = pose_error(s.T_world_keyframe_true[k], s.problem.T_world_keyframe[k]);
    a.worst_pose.translation = std::max(a.worst_pose.translation, e.translation);
    a.worst_pose.rotation_deg = std::max(a.worst_pose.rotation_deg, e.rotation_deg);
  }
  std::vector<double> d;
  for (std::size_t i = 0; i < s.p_world_true.size(); ++i)
    d.push_back((s.problem.p_world[i] - s.p_world_true[i]).norm());
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  a.median_point = d.empty() ? 0.0 : d[d.size() / 2];
  return a;
}

}  // namespace fdslam::backend::testing
