#pragma once
// Rigid alignment of 3-D correspondences with outliers: RANSAC (Fischler & Bolles 1981) over minimal
// samples of three, each solved in closed form (Horn 1987, via Umeyama's SVD with the scale fixed at 1).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fdslam/core/types.hpp"

namespace fdslam::registration {

/// Point pairs p_a[i] <-> p_b[i] (metres), each in its own frame.
struct Correspondences {
  std::vector<Vec3> p_a;
  std::vector<Vec3> p_b;

  std::size_t size() const { return p_a.size(); }
  void add(const Vec3& a, const Vec3& b) {
    p_a.push_back(a);
    p_b.push_back(b);
  }
  void append(const Correspondences& other);
};

struct RansacConfig {
  double inlier_threshold = 0.05;  ///< m; |T_a_b p_b - p_a| below this is an inlier
  int max_iterations = 20000;      ///< samples drawn at most
  double confidence = 0.999;       ///< stop once an all-inlier sample has been drawn with this probability
  /// A sample's pairwise distances must agree in both frames within this fraction (a rigid motion keeps
  /// them): most wrong samples are rejected before the solve (Open3D's edge-length checker does the same).
  double edge_length_ratio = 0.9;
  double min_sample_spread = 0.02;  ///< m; the sample's triangle sides must be at least this long
  std::size_t min_inliers = 3;      ///< fewer inliers: no estimate
  std::uint64_t seed = 1;           ///< the samples, so a run is repeatable

  /// Throws InputError naming `what` and the field for values that cannot work.
  void validate(const std::string& what) const;
};

struct RigidEstimate {
  bool found = false;
  Pose T_a_b = Pose::Identity();
  std::vector<std::size_t> inliers;  ///< indices into the correspondences, ascending
  int iterations = 0;                ///< samples drawn
};

/// The rigid motion T_a_b with the most inliers among the samples drawn, refitted to its inliers (least
/// squares, repeated while the inlier set grows). `found` is false with fewer than config.min_inliers
/// inliers (or fewer than three correspondences). Deterministic for a given seed.
RigidEstimate estimate_rigid_ransac(const Correspondences& c, const RansacConfig& config = {});

/// Least-squares rigid T_a_b over the listed pairs (Horn / Umeyama); requires >= 3 indices (asserted).
Pose fit_rigid(const Correspondences& c, const std::vector<std::size_t>& indices);

}  // namespace fdslam::registration
