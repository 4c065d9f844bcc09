#include "fdslam/eval/alignment.hpp"

#include <Eigen/SVD>
#include <cassert>

namespace fdslam::eval {

Alignment align_points(const std::vector<Vec3>& model, const std::vector<Vec3>& data, bool estimate_scale) {
  assert(model.size() == data.size() && model.size() >= 3);
  const double n = static_cast<double>(model.size());
  Vec3 mean_model = Vec3::Zero(), mean_data = Vec3::Zero();
  for (std::size_t i = 0; i < model.size(); ++i) {
    mean_model += model[i];
    mean_data += data[i];
  }
  mean_model /= n;
  mean_data /= n;

  // W = sum (data_i - mean_data)(model_i - mean_model)^T; R = U S V^T with det-correction S.
  Mat3 W = Mat3::Zero();
  double var_model = 0.0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    const Vec3 m = model[i] - mean_model;
    W += (data[i] - mean_data) * m.transpose();
    var_model += m.squaredNorm();
  }
  const Eigen::JacobiSVD<Mat3> svd(W, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 S = Mat3::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;

  Alignment a;
  a.R = svd.matrixU() * S * svd.matrixV().transpose();
  if (estimate_scale && var_model > 0.0)
    a.scale = (svd.singularValues().asDiagonal() * S).trace() / var_model;
  a.t = mean_data - a.scale * a.R * mean_model;
  return a;
}

TriangleMesh aligned(TriangleMesh mesh, const Alignment& T) {
  for (auto& v : mesh.vertices) v = T.apply(v.cast<double>()).cast<float>();
  return mesh;
}

}  // namespace fdslam::eval
