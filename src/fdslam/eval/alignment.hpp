#pragma once
#include <vector>

#include "fdslam/core/triangle_mesh.hpp"
#include "fdslam/core/types.hpp"

namespace fdslam::eval {

/// Similarity transform mapping model points onto data points: data ≈ scale * R * model + t.
struct Alignment {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  double scale = 1.0;
  Vec3 apply(const Vec3& p) const { return scale * (R * p) + t; }
};

/// Least-squares alignment of corresponding points (Horn 1987 closed form, via SVD as in TUM's
/// evaluate_ate.py `align`). With `estimate_scale`, Umeyama 1991 Eq. (42) gives the scale too.
/// Requires model.size() == data.size() >= 3 (asserted).
Alignment align_points(const std::vector<Vec3>& model, const std::vector<Vec3>& data, bool estimate_scale);

/// `mesh` with every vertex mapped by `T` (e.g. a reconstruction into the ground truth's frame by the ATE's
/// alignment); normals and colours as they are.
TriangleMesh aligned(TriangleMesh mesh, const Alignment& T);

}  // namespace fdslam::eval
