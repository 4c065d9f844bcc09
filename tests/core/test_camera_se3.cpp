#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"

namespace fdslam {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 random_axis_angle(std::mt19937& rng, double max_angle) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> a(0.0, max_angle);
  return Vec3(n(rng), n(rng), n(rng)).normalized() * a(rng);
}

// Random pixels and depths: unproject then project returns the pixel to 1e-9 px.
TEST(PinholeCamera, ProjectUndoesUnproject) {
  const PinholeCamera cam{640, 480, 517.3, 516.5, 318.6, 255.3};  // TUM fr1
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 639.0), v(0.0, 479.0), z(0.3, 8.0);
  for (int i = 0; i < 1000; ++i) {
    const double pu = u(rng), pv = v(rng), d = z(rng);
    const Vec3 p = cam.unproject(pu, pv, d);
    EXPECT_DOUBLE_EQ(p.z(), d);
    const Vec2 back = cam.project(p);
    EXPECT_NEAR(back.x(), pu, 1e-9);
    EXPECT_NEAR(back.y(), pv, 1e-9);
    EXPECT_TRUE(cam.contains(back));
  }
  EXPECT_FALSE(cam.contains({-0.01, 10.0}));
  EXPECT_FALSE(cam.contains({639.01, 10.0}));
  EXPECT_NEAR((cam.K() * Vec3(0.1, -0.2, 1.0)).head<2>().x(), cam.project({0.1, -0.2, 1.0}).x(), 1e-12);
}

// A pyramid level's camera sees a point at the scaled pixel (pixel centres stay consistent).
TEST(PinholeCamera, ScaledCameraKeepsPixelCentres) {
  const PinholeCamera cam;
  const PinholeCamera half = cam.scaled(0.5);
  EXPECT_EQ(half.width, 320);
  EXPECT_EQ(half.height, 240);
  const Vec3 p(0.3, -0.1, 2.0);
  const Vec2 full = cam.project(p), coarse = half.project(p);
  EXPECT_NEAR(coarse.x(), (full.x() + 0.5) * 0.5 - 0.5, 1e-12);
  EXPECT_NEAR(coarse.y(), (full.y() + 0.5) * 0.5 - 0.5, 1e-12);
}

TEST(PinholeCamera, ValidateRejectsImpossibleCameras) {
  PinholeCamera c;
  EXPECT_NO_THROW(c.validate("test"));
  c.fx = 0.0;
  EXPECT_THROW(c.validate("test"), InputError);
  c = {};
  c.fy = std::nan("");
  EXPECT_THROW(c.validate("test"), InputError);
  c = {};
  c.width = 0;
  EXPECT_THROW(c.validate("test"), InputError);
}

TEST(Distortion, UndistortInvertsDistortOverTheImage) {
  const Distortion fr1{0.2624, -0.9531, -0.0054, 0.0026, 1.1633};
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> x(-0.6, 0.6), y(-0.45, 0.45);
  for (int i = 0; i < 1000; ++i) {
    const Vec2 p(x(rng), y(rng));
    const Vec2 back = fr1.undistort(fr1.distort(p));
    EXPECT_NEAR(back.x(), p.x(), 1e-8);
    EXPECT_NEAR(back.y(), p.y(), 1e-8);
  }
  EXPECT_TRUE(Distortion{}.none());
  EXPECT_EQ(Distortion{}.distort({0.3, 0.2}), Vec2(0.3, 0.2));
}

// so3_exp / so3_log are inverse on random rotations up to pi (1e-8), and agree with Eigen's AngleAxis.
TEST(Se3, So3ExpAndLogAreInverseOnRandomRotations) {
  std::mt19937 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 w = random_axis_angle(rng, kPi - 1e-3);
    const Mat3 R = so3_exp(w);
    const Mat3 ref = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    EXPECT_LT((R - ref).norm(), 1e-8);
    EXPECT_LT((so3_log(R) - w).norm(), 1e-8) << w.transpose();
    EXPECT_NEAR(rotation_angle(R), w.norm(), 1e-8);
  }
  EXPECT_LT((so3_exp(Vec3(1e-12, 0, 0)) - Mat3::Identity()).norm(), 1e-11);  // near zero
  EXPECT_LT(so3_log(Mat3::Identity()).norm(), 1e-12);
}

TEST(Se3, OrthonormalizeFindsTheNearestRotationAndPoseHelpersAgree) {
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 1e-4);
  for (int i = 0; i < 100; ++i) {
    const Mat3 R = so3_exp(random_axis_angle(rng, kPi - 1e-3));
    Mat3 off = R;
    for (int k = 0; k < 9; ++k) off.data()[k] += noise(rng);
    const Mat3 fixed = orthonormalize(off);
    EXPECT_LT((fixed.transpose() * fixed - Mat3::Identity()).norm(), 1e-12);
    EXPECT_NEAR(fixed.determinant(), 1.0, 1e-12);
    EXPECT_LT((fixed - R).norm(), 1e-3);
  }
  const Quat q(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  const Pose T = pose_from_tq({1, 2, 3}, Quat(2.0 * q.w(), 2.0 * q.x(), 2.0 * q.y(), 2.0 * q.z()));
  EXPECT_LT((T.linear() - q.toRotationMatrix()).norm(), 1e-12);  // the quaternion is normalised
  EXPECT_TRUE(within(T, 3.75, 17.3));                            // |t| = 3.742, 17.19 deg
  EXPECT_FALSE(within(T, 3.7, 17.3));
  EXPECT_FALSE(within(T, 3.75, 17.0));
  EXPECT_TRUE(is_finite(T));
  Pose bad = T;
  bad.translation().x() = std::nan("");
  EXPECT_FALSE(is_finite(bad));
}

}  // namespace
}  // namespace fdslam
