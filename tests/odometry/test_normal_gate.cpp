#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fdslam/odometry/normal_gate.hpp"

namespace fdslam::odometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

float cos_deg(double a) {
  return static_cast<float>(std::cos(a * kDeg));
}

/// The gate angle (deg) of a table entry.
double angle_of(float min_cos) {
  return std::acos(double(min_cos)) / kDeg;
}

TEST(NormalGate, DepthBinsClampAtBothEnds) {
  EXPECT_EQ(gate_depth_bin(-1.0f), 0);
  EXPECT_EQ(gate_depth_bin(0.1f), 0);
  EXPECT_EQ(gate_depth_bin(1.3f), 5);  // 0.25 m bins
  EXPECT_EQ(gate_depth_bin(100.0f), kGateDepthBins - 1);
}

TEST(NormalGate, WidensOnlyTheBinsWhoseNormalsDisagree) {
  NormalGateConfig c;  // 20 to 60 deg, 2 x median, 100 samples
  NormalSpread s;
  for (int i = 0; i < 500; ++i) {
    s.add(1.1f, cos_deg(4.0 + 0.01 * i));   // 4-9 deg at 1.1 m: 2 x median < 20, stays 20
    s.add(4.6f, cos_deg(10.0 + 0.04 * i));  // 10-30 deg at 4.6 m: median 20, gate 40
    s.add(5.6f, cos_deg(40.0 + 0.02 * i));  // 40-50 deg at 5.6 m: 2 x median > 60, capped at 60
  }
  for (int i = 0; i < 99; ++i) s.add(3.1f, cos_deg(45.0));  // too few to say anything at 3.1 m
  const auto gate = widened_normal_gate(s, c);
  EXPECT_NEAR(angle_of(gate[std::size_t(gate_depth_bin(1.1f))]), 20.0, 1e-3);
  EXPECT_NEAR(angle_of(gate[std::size_t(gate_depth_bin(4.6f))]), 40.0, 1.0);  // bins are ~0.6 deg wide
  EXPECT_NEAR(angle_of(gate[std::size_t(gate_depth_bin(5.6f))]), 60.0, 1e-3);
  EXPECT_NEAR(angle_of(gate[std::size_t(gate_depth_bin(3.1f))]), 20.0, 1e-3);
  EXPECT_NEAR(angle_of(gate[0]), 20.0, 1e-3);  // empty bin

  // Merging two halves gives the histogram of the whole.
  NormalSpread a, b;
  for (int i = 0; i < 500; ++i) (i % 2 ? a : b).add(4.6f, cos_deg(10.0 + 0.04 * i));
  a.merge(b);
  NormalSpread whole;
  for (int i = 0; i < 500; ++i) whole.add(4.6f, cos_deg(10.0 + 0.04 * i));
  EXPECT_EQ(a.counts, whole.counts);
  EXPECT_EQ(widened_normal_gate(NormalSpread{}, c)[7], cos_deg(20.0));
}

TEST(NormalGate, AnglesBeyondNinetyDegreesLandInTheLastBin) {
  NormalSpread s;
  for (int i = 0; i < 200; ++i) s.add(2.0f, -0.5f);  // 120 deg
  const auto gate = widened_normal_gate(s, {});
  EXPECT_NEAR(angle_of(gate[std::size_t(gate_depth_bin(2.0f))]), 60.0, 1e-3);
}

}  // namespace
}  // namespace fdslam::odometry
