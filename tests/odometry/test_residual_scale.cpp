#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fdslam/odometry/residual_scale.hpp"

namespace fdslam::odometry {
namespace {

ResidualHistogram gaussian_residuals(double sigma, int n, float range, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  ResidualHistogram h;
  h.range = range;
  for (int i = 0; i < n; ++i) h.add(static_cast<float>(std::fabs(noise(rng))), 0.25f);
  return h;
}

TEST(ResidualScale, MedianOfGaussianResidualsGivesTheirSigma) {
  const ResidualHistogram g = gaussian_residuals(0.004, 20000, 0.05f, 1);  // 4 mm in a 5 cm gate
  const ResidualHistogram p = gaussian_residuals(0.03, 20000, 0.25f, 2);
  const ResidualScaleConfig c;
  const TermScales s = measure_term_scales(g, p, {}, c);
  EXPECT_NEAR(s.huber_geometric / c.huber_k, 0.004, 0.004 * 0.03);
  EXPECT_NEAR(s.huber_photometric / c.huber_k, 0.03, 0.03 * 0.03);
  EXPECT_NEAR(s.geometric_factor, 4.0, 1e-9);  // 1 / the mean depth weight 0.25
  EXPECT_NEAR(s.photometric_factor, 4.0, 1e-9);
}

TEST(ResidualScale, OutliersBarelyMoveTheScale) {
  ResidualHistogram g = gaussian_residuals(0.004, 7000, 0.05f, 3);
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> far(0.0f, 0.05f);
  for (int i = 0; i < 3000; ++i) g.add(far(rng), 0.25f);  // 30 % spread over the whole gate
  const TermScales s = measure_term_scales(g, {}, {}, {});
  // The standard deviation of these residuals is ~3.5x sigma; the median grows ~1.4x.
  EXPECT_LT(s.huber_geometric / ResidualScaleConfig{}.huber_k, 0.004 * 1.5);
}

TEST(ResidualScale, MergedHistogramsAgreeWithOne) {
  ResidualHistogram a = gaussian_residuals(0.01, 5000, 0.1f, 5), b = gaussian_residuals(0.01, 5000, 0.1f, 6);
  ResidualHistogram whole = a;
  whole.merge(b);
  EXPECT_EQ(whole.total, 10000u);
  EXPECT_GT(whole.median(), std::min(a.median(), b.median()));
  EXPECT_LT(whole.median(), std::max(a.median(), b.median()));
}

TEST(ResidualScale, FewResidualsKeepThePreviousScaleAndNoiseFreeOnesTheFloor) {
  TermScales previous;
  previous.huber_geometric = 0.02;
  previous.photometric_factor = 3.0;
  ResidualHistogram few;
  few.range = 0.05f;
  for (int i = 0; i < 10; ++i) few.add(0.001f, 1.0f);
  ResidualHistogram exact;
  exact.range = 0.25f;
  for (int i = 0; i < 1000; ++i) exact.add(0.0f, 1.0f);
  const ResidualScaleConfig c;
  const TermScales s = measure_term_scales(few, exact, previous, c);
  EXPECT_DOUBLE_EQ(s.huber_geometric, 0.02);
  EXPECT_DOUBLE_EQ(s.huber_photometric, c.min_photometric);
  EXPECT_DOUBLE_EQ(s.photometric_factor, 1.0);
  EXPECT_DOUBLE_EQ(ResidualHistogram{}.median(), 0.0);
}

}  // namespace
}  // namespace fdslam::odometry
