#pragma once
// Plain float types of the per-voxel / per-pixel kernels of every module (map, odometry): no Eigen, no
// OpenCV, no allocation, so a CUDA backend can compile the same kernels later (define FDSLAM_HD as
// __host__ __device__ there; cf. Open3D t/geometry/kernel, InfiniTAM Shared/). Conversions from the
// double-precision Eigen types are in kernel_conversions.hpp.
#ifndef FDSLAM_HD
#define FDSLAM_HD
#endif

namespace fdslam::kernels {

struct Float3 {
  float x = 0.0f, y = 0.0f, z = 0.0f;
};
FDSLAM_HD inline Float3 operator+(Float3 a, Float3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
FDSLAM_HD inline Float3 operator-(Float3 a, Float3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
FDSLAM_HD inline Float3 operator*(float s, Float3 a) {
  return {s * a.x, s * a.y, s * a.z};
}
FDSLAM_HD inline float dot(Float3 a, Float3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
FDSLAM_HD inline Float3 cross(Float3 a, Float3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
FDSLAM_HD inline float squared_norm(Float3 a) {
  return dot(a, a);
}

/// A rigid transform T_a_b in float: p_a = R p_b + t, R row-major.
struct RigidF {
  float r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  float t[3] = {0, 0, 0};

  FDSLAM_HD Float3 rotate(Float3 p) const {
    return {r[0] * p.x + r[1] * p.y + r[2] * p.z, r[3] * p.x + r[4] * p.y + r[5] * p.z,
            r[6] * p.x + r[7] * p.y + r[8] * p.z};
  }
  /// R^T p (the inverse rotation).
  FDSLAM_HD Float3 rotate_inverse(Float3 p) const {
    return {r[0] * p.x + r[3] * p.y + r[6] * p.z, r[1] * p.x + r[4] * p.y + r[7] * p.z,
            r[2] * p.x + r[5] * p.y + r[8] * p.z};
  }
  FDSLAM_HD Float3 apply(Float3 p) const { return rotate(p) + Float3{t[0], t[1], t[2]}; }
  FDSLAM_HD Float3 column(int c) const { return {r[c], r[3 + c], r[6 + c]}; }
};

/// Pinhole intrinsics (px; pixel centres at integers): u = fx x / z + cx, v = fy y / z + cy, and the image
/// size (fdslam::PinholeCamera).
struct CameraF {
  float fx = 1.0f, fy = 1.0f, cx = 0.0f, cy = 0.0f;
  int width = 0, height = 0;

  /// K^-1 (u, v, 1): the camera-frame ray with z = 1.
  FDSLAM_HD Float3 ray(float u, float v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0f}; }
};

}  // namespace fdslam::kernels
