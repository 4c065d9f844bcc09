#pragma once
// Per-pixel kernels of the RGB-D tracker: plain inline functions over plain float data (no Eigen, no
// OpenCV, no allocation), so a CUDA backend can compile the same source (define FDSLAM_HD as
// __host__ __device__ there).
//
// Parameterisation (used by every Jacobian here and by the solver): a twist xi = (upsilon, omega),
// translation first, in the MODEL camera frame, applied by LEFT multiplication T <- exp(xi) * T (see se3_exp
// in motion.hpp). For p_m = T * p_c, a left perturbation gives p_m(xi) ~= p_m + upsilon + omega x p_m, so
//   d p_m / d xi = [ I | -[p_m]x ].
// Any residual r = a . p_m(xi) + const to first order then has the Jacobian [a ; p_m x a] (since
// a . (omega x p) = omega . (p x a)); both terms below are of that form.
#include <cmath>

#include "fdslam/core/kernel_math.hpp"
#include "fdslam/odometry/normal_gate.hpp"

namespace fdslam::odometry::kernels {

using fdslam::kernels::CameraF;
using fdslam::kernels::cross;
using fdslam::kernels::dot;
using fdslam::kernels::Float3;
using fdslam::kernels::RigidF;
using fdslam::kernels::squared_norm;

/// Projects p (z > 0) to sub-pixel (u, v); false when behind the camera.
FDSLAM_HD inline bool project(const CameraF& K, Float3 p, float& u, float& v) {
  if (!(p.z > 0.0f)) return false;
  const float inv_z = 1.0f / p.z;
  u = K.fx * p.x * inv_z + K.cx;
  v = K.fy * p.y * inv_z + K.cy;
  return true;
}

/// Nearest pixel of (u, v), false outside the image (projective data association, Newcombe 2011 Sec. 3.5).
FDSLAM_HD inline bool nearest_pixel(const CameraF& K, float u, float v, int& ui, int& vi) {
  ui = static_cast<int>(std::floor(u + 0.5f));
  vi = static_cast<int>(std::floor(v + 0.5f));
  return ui >= 0 && vi >= 0 && ui < K.width && vi < K.height;
}

/// Bilinear sample of a float image (row stride in floats) at (u, v), which must satisfy
/// 0 <= u < width - 1 and 0 <= v < height - 1 (checked by the caller). NaN pixels propagate, so a NaN result
/// means "a neighbour is invalid".
FDSLAM_HD inline float bilinear(const float* image, int stride, float u, float v) {
  const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
  const float a = u - static_cast<float>(u0), b = v - static_cast<float>(v0);
  const float* r0 = image + v0 * stride + u0;
  const float* r1 = r0 + stride;
  return (1.0f - b) * ((1.0f - a) * r0[0] + a * r0[1]) + b * ((1.0f - a) * r1[0] + a * r1[1]);
}

/// True when (u, v) leaves room for bilinear(): 0 <= u < width - 1, 0 <= v < height - 1.
FDSLAM_HD inline bool inside_bilinear(const CameraF& K, float u, float v) {
  return u >= 0.0f && v >= 0.0f && u < K.width - 1.0f && v < K.height - 1.0f;
}

/// A float image as plain data: pixel (u, v), channel c at data[v * stride + u * channels + c].
struct ImageView {
  const float* data = nullptr;
  int stride = 0;  ///< floats per row
  int channels = 1;
};
FDSLAM_HD inline Float3 at3(const ImageView& m, int u, int v) {
  const float* p = m.data + v * m.stride + u * 3;
  return {p[0], p[1], p[2]};
}

/// Association gates (Newcombe 2011 Eq. 21-22; Whelan 2015 Sec. 3.1): squared point distance (m^2) and the
/// cosine of the largest angle between the rotated frame normal and the model normal, either one for all
/// pixels or, when min_cos_by_depth is set, one per depth bin of the frame point (normal_gate.hpp).
struct Gates {
  float max_distance_sq = 0.01f;
  float min_normal_cos = 0.866f;
  const float* min_cos_by_depth = nullptr;  ///< kGateDepthBins entries, or nullptr
};

/// A model point and normal matched to a frame point by projective data association.
struct Match {
  Float3 p_m;             ///< the frame point in the model camera, T p_c (m)
  float u, v;             ///< its sub-pixel projection in the model image (px)
  Float3 q_m;             ///< model point at the nearest pixel (m)
  Float3 n_m;             ///< model unit normal there
  bool on_model = false;  ///< the projection found a model surface (whether or not the gates passed)
  bool close = false;     ///< ... within the distance gate (whether or not the normal gate passed)
  float normal_cos = 0;   ///< (R n_c) . n_m, set when close
};

/// Projective data association (Newcombe 2011 Sec. 3.5): transforms the frame point p_c (normal n_c) into
/// the model camera, projects it, takes the model point / normal at the nearest pixel and applies the gates.
/// Returns false when there is no model surface there or a gate rejects it.
FDSLAM_HD inline bool associate(const RigidF& T, Float3 p_c, Float3 n_c, const CameraF& K,
                                const ImageView& model_points, const ImageView& model_normals,
                                const Gates& gates, Match& m) {
  m.p_m = T.apply(p_c);
  int ui = 0, vi = 0;
  if (!project(K, m.p_m, m.u, m.v) || !nearest_pixel(K, m.u, m.v, ui, vi)) return false;
  m.q_m = at3(model_points, ui, vi);
  if (m.q_m.x != m.q_m.x) return false;  // NaN: no model surface
  m.on_model = true;
  if (squared_norm(m.p_m - m.q_m) > gates.max_distance_sq) return false;
  m.close = true;
  m.n_m = at3(model_normals, ui, vi);
  m.normal_cos = dot(T.rotate(n_c), m.n_m);
  const float min_cos =
      gates.min_cos_by_depth ? gates.min_cos_by_depth[gate_depth_bin(p_c.z)] : gates.min_normal_cos;
  return m.normal_cos >= min_cos;
}

/// Point-to-plane residual r = n_m . (T p_c - q_m) (m) (Newcombe 2011 KinectFusion Eq. 23 / Whelan 2015
/// ElasticFusion Eq. 3) and its Jacobian w.r.t. xi (left update): J = [n_m ; p_m x n_m].
/// `p_m` = T p_c (already transformed), `q_m` / `n_m` the model point / unit normal at its pixel.
FDSLAM_HD inline float point_to_plane(Float3 p_m, Float3 q_m, Float3 n_m, float J[6]) {
  const Float3 c = cross(p_m, n_m);
  J[0] = n_m.x, J[1] = n_m.y, J[2] = n_m.z, J[3] = c.x, J[4] = c.y, J[5] = c.z;
  return dot(n_m, p_m - q_m);
}

/// Photometric residual r = I_model(pi(T p_c)) - I_frame(u_c) (intensity in [0, 1]; Whelan 2015 Eq. 4,
/// Kerl 2013 DVO Eq. 6) and its Jacobian w.r.t. xi: J = grad I_model (1x2) * d pi / d p (2x3) * [I |
/// -[p_m]x]. `model_intensity` and (gu, gv) = dI/du, dI/dv (1/px) are sampled at the projection of p_m.
FDSLAM_HD inline float photometric(const CameraF& K, Float3 p_m, float model_intensity, float gu, float gv,
                                   float frame_intensity, float J[6]) {
  const float inv_z = 1.0f / p_m.z;
  const float gx = gu * K.fx * inv_z, gy = gv * K.fy * inv_z;
  const Float3 a{gx, gy, -(gx * p_m.x + gy * p_m.y) * inv_z};  // (d pi / d p)^T grad I
  const Float3 c = cross(p_m, a);
  J[0] = a.x, J[1] = a.y, J[2] = a.z, J[3] = c.x, J[4] = c.y, J[5] = c.z;
  return model_intensity - frame_intensity;
}

/// IRLS weight of the Huber loss for a residual already divided by its scale, threshold 1:
/// w = 1 for |e| <= 1, 1 / |e| beyond (Huber 1964; Kerl 2013 Sec. IV-B uses the same IRLS scheme).
FDSLAM_HD inline float huber_weight(float e) {
  const float a = std::fabs(e);
  return a <= 1.0f ? 1.0f : 1.0f / a;
}

/// Huber loss of a normalised residual: e^2 / 2 inside, |e| - 1/2 outside.
FDSLAM_HD inline float huber_loss(float e) {
  const float a = std::fabs(e);
  return a <= 1.0f ? 0.5f * e * e : a - 0.5f;
}

/// Normal-equation weight from the frame point's depth z (m): (1 m / z)^power. Kinect depth noise grows as
/// sigma_z ~ 1.4e-3 z^2 (Khoshelham & Elberink 2012); see TrackerConfig::inverse_depth_power.
FDSLAM_HD inline float depth_weight(float z, float power) {
  const float inv_z = 1.0f / z;
  if (power == 3.0f) return inv_z * inv_z * inv_z;
  if (power == 2.0f) return inv_z * inv_z;
  if (power == 1.0f) return inv_z;
  if (power == 0.0f) return 1.0f;
  return std::pow(inv_z, power);
}

/// Largest depth difference (m) between pixels treated as one surface when downsampling or taking normals:
/// 3 sigma of a Kinect-like noise sigma(z) = 3 mm + 1.5e-3 z^2 (the 3-sigma rule of Newcombe 2011 Sec. 3.2).
FDSLAM_HD inline float depth_jump_threshold(float z) {
  return 3.0f * (0.003f + 0.0015f * z * z);
}

/// Depth-aware 2x2 reduction (Newcombe 2011 Sec. 3.2, with a median reference instead of the centre pixel,
/// which a 2x2 block does not have): the reference is the lower median of the valid depths (> 0) among z[4];
/// returns a bit mask of the pixels within depth_jump_threshold of it (0 when none is valid), so foreground
/// and background are never mixed. `mean` receives their mean depth.
FDSLAM_HD inline int consistent_subset(const float z[4], float& mean) {
  // Plain comparisons, not fminf / fmaxf: those are libm calls without -ffast-math, and z holds no NaN.
  const auto min2 = [](float a, float b) { return b < a ? b : a; };
  const auto max2 = [](float a, float b) { return a < b ? b : a; };
  const float lo = min2(min2(z[0], z[1]), min2(z[2], z[3]));
  const float hi = max2(max2(z[0], z[1]), max2(z[2], z[3]));
  if (lo > 0.0f && hi - lo <= depth_jump_threshold(lo)) {  // common case: one surface, all valid
    mean = 0.25f * (z[0] + z[1] + z[2] + z[3]);
    return 0b1111;
  }
  float s[4];
  int n = 0;
  for (int i = 0; i < 4; ++i)
    if (z[i] > 0.0f) s[n++] = z[i];
  if (n == 0) return 0;
  for (int i = 1; i < n; ++i)  // insertion sort of at most 4 values
    for (int j = i; j > 0 && s[j - 1] > s[j]; --j) {
      const float tmp = s[j];
      s[j] = s[j - 1], s[j - 1] = tmp;
    }
  const float ref = s[(n - 1) / 2], thr = depth_jump_threshold(ref);
  int mask = 0, count = 0;
  float sum = 0.0f;
  for (int i = 0; i < 4; ++i)
    if (z[i] > 0.0f && std::fabs(z[i] - ref) <= thr) mask |= 1 << i, sum += z[i], ++count;
  mean = sum / static_cast<float>(count);
  return mask;
}

}  // namespace fdslam::odometry::kernels
