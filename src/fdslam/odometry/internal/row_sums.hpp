#pragma once
// The per-row partial sums of linearize(): w J^T J and w J^T e of one image row's residuals in float.
#include <cstddef>

#include "fdslam/odometry/linearize.hpp"

namespace fdslam::odometry::internal {

/// Each row of the 6x6 is padded to 8 lanes, so an update is six short vector multiply-adds where the double
/// upper triangle takes 27 scalar ones. linearize() adds a row's sums to the double NormalEquations once per
/// row: a row holds at most a few hundred residuals, so float's rounding over it stays near 1e-5 relative,
/// and the sums over the image are still double.
struct RowSums {
  alignas(32) float H[6][8] = {};
  alignas(32) float g[8] = {};

  /// Adds w J^T J and w J^T e (J, e already normalised).
  void add(const float J[6], float e, float w) {
    const float j[8] = {J[0], J[1], J[2], J[3], J[4], J[5], 0.0f, 0.0f};
    for (int r = 0; r < 6; ++r) {
      const float wj = w * J[r];
      for (int c = 0; c < 8; ++c) H[r][c] += wj * j[c];
    }
    const float we = w * e;
    for (int c = 0; c < 8; ++c) g[c] += we * j[c];
  }

  /// Adds the upper triangle and g to `ne` (NormalEquations' layout).
  void flush(NormalEquations& ne) const {
    std::size_t k = 0;
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c) ne.H[k++] += H[r][c];
    for (int i = 0; i < 6; ++i) ne.g[std::size_t(i)] += g[i];
  }
};

}  // namespace fdslam::odometry::internal
