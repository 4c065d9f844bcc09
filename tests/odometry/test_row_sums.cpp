// internal::RowSums, linearize()'s per-row float sums, against the double sums they replace.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fdslam/odometry/internal/row_sums.hpp"

namespace fdslam::odometry {
namespace {

TEST(RowSums, AgreeWithDoubleSumsOfRandomRows) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> jac(-50.0f, 50.0f), err(-1.5f, 1.5f), weight(0.0f, 2.0f);
  NormalEquations ne;
  double H[6][6] = {}, g[6] = {}, H_abs[6][6] = {}, g_abs[6] = {};
  for (int row = 0; row < 240; ++row) {  // 240 rows of 320 residuals: one 320x240 level, every pixel
    internal::RowSums sums;
    for (int u = 0; u < 320; ++u) {
      float J[6];
      for (float& j : J) j = jac(rng);
      const float e = err(rng), w = weight(rng);
      sums.add(J, e, w);
      for (int r = 0; r < 6; ++r) {
        for (int c = 0; c < 6; ++c) {
          H[r][c] += double(w) * J[r] * J[c];
          H_abs[r][c] += std::fabs(double(w) * J[r] * J[c]);
        }
        g[r] += double(w) * e * J[r];
        g_abs[r] += std::fabs(double(w) * e * J[r]);
      }
    }
    sums.flush(ne);
  }
  // Float's rounding over one row of 320 terms: well under 1e-5 of the sum of the terms' magnitudes.
  const Eigen::Matrix<double, 6, 6> A = ne.hessian();
  const Eigen::Matrix<double, 6, 1> b = ne.gradient();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(A(r, c), H[r][c], 1e-5 * H_abs[r][c]) << r << "," << c;
    EXPECT_NEAR(b(r), g[r], 1e-5 * g_abs[r]) << r;
  }
}

TEST(RowSums, FlushAddsToWhatIsThere) {
  NormalEquations ne;
  const float J[6] = {1, 2, 3, 4, 5, 6};
  for (int i = 0; i < 2; ++i) {
    internal::RowSums sums;
    sums.add(J, 0.5f, 2.0f);
    sums.flush(ne);
  }
  const Eigen::Matrix<double, 6, 6> A = ne.hessian();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) EXPECT_EQ(A(r, c), 2.0 * 2.0 * J[r] * J[c]) << r << "," << c;
    EXPECT_EQ(ne.gradient()(r), 2.0 * 2.0 * 0.5 * J[r]) << r;
  }
}

}  // namespace
}  // namespace fdslam::odometry
