// linearize(): its AVX2 row loop against the plain one.
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include "fdslam/core/cpu_features.hpp"
#include "fdslam/odometry/linearize.hpp"
#include "odometry_test_util.hpp"

namespace fdslam::odometry {
namespace {

/// One linearisation with one thread, so that the rows are joined in one order (parallel_reduce's joins
/// otherwise differ from call to call in the last bits).
NormalEquations linearize_alone(const ModelLevel& model, const SurfaceImage& frame, const Pose& T,
                                const LinearizeParams& p) {
  tbb::task_arena one(1);
  return one.execute([&] { return linearize(model, frame, T, p); });
}

void expect_same_bits(const NormalEquations& a, const NormalEquations& b) {
  for (std::size_t i = 0; i < a.H.size(); ++i) EXPECT_EQ(a.H[i], b.H[i]) << "H " << i;
  for (std::size_t i = 0; i < a.g.size(); ++i) EXPECT_EQ(a.g[i], b.g[i]) << "g " << i;
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.on_model, b.on_model);
  EXPECT_EQ(a.photometric_count, b.photometric_count);
  EXPECT_EQ(a.sum_sq_geometric, b.sum_sq_geometric);
  EXPECT_EQ(a.sum_sq_photometric, b.sum_sq_photometric);
  EXPECT_EQ(a.sum_depth, b.sum_depth);
  EXPECT_EQ(a.brightness.w, b.brightness.w);
  EXPECT_EQ(a.brightness.f, b.brightness.f);
  EXPECT_EQ(a.brightness.m, b.brightness.m);
  EXPECT_EQ(a.spread.counts, b.spread.counts);
  EXPECT_EQ(a.geometric_residuals.counts, b.geometric_residuals.counts);
  EXPECT_EQ(a.geometric_residuals.sum_depth_weight, b.geometric_residuals.sum_depth_weight);
  EXPECT_EQ(a.photometric_residuals.counts, b.photometric_residuals.counts);
  EXPECT_EQ(a.photometric_residuals.sum_depth_weight, b.photometric_residuals.sum_depth_weight);
}

// The AVX2 loop is the plain loop compiled for AVX2 without FMA: every sum and statistic has the same bits,
// with each optional term and statistic on, a per-depth normal gate and a gain, on noisy frames tracked from
// a pose off the truth (so that the gates and the Huber weights both cut).
TEST(Linearize, TheAvx2RowLoopGivesThePlainLoopsBits) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2: only the plain row loop runs here";
  const sim::Scene scene = sim::make_default_scene(1);
  const PinholeCamera cam = testing::small_camera();
  const Pose T_a = testing::reference_view(), T_b = T_a * testing::typical_motion();
  const RgbdFrame a = sim::render_frame(scene, cam, T_a, /*noisy=*/true, 11);
  const RgbdFrame b = sim::render_frame(scene, cam, T_b, /*noisy=*/true, 12);
  const ModelLevel model = prepare_model_level(testing::surface_from_depth(a.depth, a.colour, cam));
  const FramePyramid frame = build_pyramid(b.depth, b.colour, cam, 1);
  const Pose T = testing::typical_motion() * testing::make_pose({0.004, 0.002, -0.003}, {1, 0, 1}, 0.5);

  std::array<float, kGateDepthBins> gate;
  for (std::size_t i = 0; i < gate.size(); ++i) gate[i] = 0.95f - 0.02f * static_cast<float>(i);
  LinearizeParams p;
  p.weight_photometric = 0.5f;
  p.gain = 1.05f;
  p.gain_sums = true;
  p.normal_spread = true;
  p.residual_histograms = true;
  for (const bool per_depth_gate : {false, true}) {
    SCOPED_TRACE(per_depth_gate ? "per-depth normal gate" : "one normal gate");
    p.min_normal_cos_by_depth = per_depth_gate ? gate.data() : nullptr;
    p.simd = false;
    const NormalEquations plain = linearize_alone(model, frame.levels[0], T, p);
    p.simd = true;
    const NormalEquations avx2 = linearize_alone(model, frame.levels[0], T, p);
    ASSERT_GT(plain.inliers, 1000u);
    ASSERT_GT(plain.photometric_count, 1000u);
    ASSERT_LT(plain.inliers, plain.on_model);  // the gates rejected some pairs
    expect_same_bits(plain, avx2);
  }
}

}  // namespace
}  // namespace fdslam::odometry
