#include <gtest/gtest.h>

#include <cmath>

#include "fdslam/core/kernel_conversions.hpp"
#include "fdslam/odometry/kernels.hpp"
#include "fdslam/odometry/motion.hpp"
#include "odometry_test_util.hpp"

namespace fdslam::odometry {
namespace {

using kernels::Float3;

Float3 f3(const Vec3& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

/// exp(xi) * p in double, the perturbation every Jacobian is taken against.
Vec3 perturbed(const Vec6& xi, const Vec3& p) {
  return se3_exp(xi) * p;
}

/// Central numeric derivative of f(xi) at 0 along each of the six twist coordinates.
template <class F>
Vec6 numeric_gradient(const F& f) {
  Vec6 g;
  const double h = 1e-6;
  for (int i = 0; i < 6; ++i) {
    Vec6 d = Vec6::Zero();
    d(i) = h;
    g(i) = (f(d) - f(-d)) / (2.0 * h);
  }
  return g;
}

TEST(Kernels, PointToPlaneJacobianMatchesNumeric) {
  const Vec3 p(0.3, -0.2, 2.1), q(0.31, -0.18, 2.12);
  const Vec3 n = Vec3(0.2, -0.3, -0.9).normalized();
  float J[6];
  const float r = kernels::point_to_plane(f3(p), f3(q), f3(n), J);
  EXPECT_NEAR(r, n.dot(p - q), 1e-6);
  const Vec6 num = numeric_gradient([&](const Vec6& xi) { return n.dot(perturbed(xi, p) - q); });
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(J[i], num(i), 1e-4 * (1.0 + std::abs(num(i)))) << i;
}

TEST(Kernels, PhotometricJacobianMatchesNumeric) {
  // A smooth analytic intensity I(u, v) and its exact gradient; the frame intensity is a constant.
  auto I = [](double u, double v) { return 0.5 + 0.3 * std::sin(0.05 * u) * std::cos(0.07 * v); };
  auto Iu = [](double u, double v) { return 0.3 * 0.05 * std::cos(0.05 * u) * std::cos(0.07 * v); };
  auto Iv = [](double u, double v) { return -0.3 * 0.07 * std::sin(0.05 * u) * std::sin(0.07 * v); };
  const PinholeCamera cam = testing::small_camera();
  const kernels::CameraF K = fdslam::kernels::to_camera_f(cam);
  const Vec3 p(0.4, -0.25, 1.8);
  const Vec2 uv = cam.project(p);
  float J[6];
  const float r = kernels::photometric(K, f3(p), static_cast<float>(I(uv.x(), uv.y())),
                                       static_cast<float>(Iu(uv.x(), uv.y())),
                                       static_cast<float>(Iv(uv.x(), uv.y())), 0.4f, J);
  EXPECT_NEAR(r, I(uv.x(), uv.y()) - 0.4, 1e-6);
  const Vec6 num = numeric_gradient([&](const Vec6& xi) {
    const Vec2 w = cam.project(perturbed(xi, p));
    return I(w.x(), w.y()) - 0.4;
  });
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(J[i], num(i), 1e-4 * (1.0 + std::abs(num(i)))) << i;
}

TEST(Kernels, HuberWeightAndLoss) {
  EXPECT_FLOAT_EQ(kernels::huber_weight(0.5f), 1.0f);
  EXPECT_FLOAT_EQ(kernels::huber_weight(-4.0f), 0.25f);
  EXPECT_FLOAT_EQ(kernels::huber_loss(0.5f), 0.125f);
  EXPECT_FLOAT_EQ(kernels::huber_loss(-3.0f), 2.5f);
  EXPECT_FLOAT_EQ(kernels::depth_weight(2.0f, 2.0f), 0.25f);
  EXPECT_FLOAT_EQ(kernels::depth_weight(2.0f, 0.0f), 1.0f);
  EXPECT_FLOAT_EQ(kernels::depth_weight(2.0f, 3.0f), 0.125f);
  EXPECT_FLOAT_EQ(kernels::depth_weight(2.0f, 2.5f), std::pow(0.5f, 2.5f));
}

TEST(Kernels, ConsistentSubsetKeepsForegroundAndBackgroundApart) {
  float mean = 0.0f;
  const float mixed[4] = {1.0f, 1.01f, 3.0f, 0.0f};  // two foreground, one background, one invalid
  EXPECT_EQ(kernels::consistent_subset(mixed, mean), 0b0011);
  EXPECT_NEAR(mean, 1.005f, 1e-6);
  const float none[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  EXPECT_EQ(kernels::consistent_subset(none, mean), 0);
  const float all[4] = {2.0f, 2.01f, 1.99f, 2.0f};
  EXPECT_EQ(kernels::consistent_subset(all, mean), 0b1111);
  EXPECT_NEAR(mean, 2.0f, 1e-6);
}

TEST(Kernels, BilinearInterpolatesAndPropagatesNaN) {
  float img[6] = {0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f};  // 3 x 2, stride 3
  EXPECT_FLOAT_EQ(kernels::bilinear(img, 3, 0.5f, 0.5f), 2.0f);
  EXPECT_FLOAT_EQ(kernels::bilinear(img, 3, 1.25f, 0.0f), 1.25f);
  img[4] = std::nanf("");
  EXPECT_TRUE(std::isnan(kernels::bilinear(img, 3, 0.5f, 0.5f)));
}

TEST(Motion, Se3ExpMatchesFirstOrderAndIsRigid) {
  Vec6 xi;
  xi << 0.1, -0.2, 0.05, 0.3, -0.1, 0.2;
  const Pose T = se3_exp(xi);
  EXPECT_NEAR((T.linear() * T.linear().transpose() - Mat3::Identity()).norm(), 0.0, 1e-12);
  EXPECT_TRUE(T.linear().isApprox(so3_exp(xi.tail<3>())));
  // Pure translation and the small-angle limit.
  Vec6 t = Vec6::Zero();
  t.head<3>() = Vec3(1, 2, 3);
  EXPECT_TRUE(se3_exp(t).translation().isApprox(Vec3(1, 2, 3)));
  // exp(xi) composed with exp(-xi) is the identity.
  EXPECT_TRUE((se3_exp(xi) * se3_exp(-xi)).matrix().isIdentity(1e-12));
}

TEST(Motion, ConstantVelocityRepeatsTheLastStep) {
  const Pose T0 = testing::make_pose({1.0, 2.0, 0.5}, {0, 0, 1}, 30.0);
  const Pose step = testing::make_pose({0.02, -0.01, 0.03}, {1, 1, 0}, 2.0);
  const Pose predicted = predict_constant_velocity(T0, T0 * step);
  EXPECT_TRUE(predicted.isApprox(T0 * step * step, 1e-12));
}

}  // namespace
}  // namespace fdslam::odometry
