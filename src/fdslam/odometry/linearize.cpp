#include "fdslam/odometry/linearize.hpp"

#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "fdslam/core/cpu_features.hpp"
#include "fdslam/core/kernel_conversions.hpp"
#include "fdslam/odometry/internal/row_sums.hpp"
#include "fdslam/odometry/kernels.hpp"

namespace fdslam::odometry {
namespace {

using kernels::Float3;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kPhotometricHistogramRange = 0.25f;  // intensity units; a median beyond is no scale anyway

kernels::ImageView view(const cv::Mat& m) {
  if (m.empty()) return {};
  return {m.ptr<float>(0), static_cast<int>(m.step1()), m.channels()};
}

/// Everything the per-pixel loop reads, as plain data.
struct Context {
  kernels::RigidF T;
  kernels::CameraF K;  ///< model camera
  kernels::ImageView model_points, model_normals, model_intensity, grad_u, grad_v;
  kernels::ImageView frame_points, frame_normals, frame_intensity;
  kernels::Gates gates;
  LinearizeParams p;
  bool photometric = false;
  int width = 0;  ///< frame width
};

using internal::RowSums;

// The row loop's functions are always inlined, so that add_row_avx2 compiles all of it for AVX2.
#define FDSLAM_ROW_INLINE [[gnu::always_inline]] inline

/// Adds the photometric residual (Eq. 2) of match m for the frame pixel of intensity i_f, when the model
/// intensity and gradients exist at the projection.
FDSLAM_ROW_INLINE void add_photometric(const Context& c, const kernels::Match& m, float i_f, float w_z,
                                       NormalEquations& ne, RowSums& sums) {
  if (!kernels::inside_bilinear(c.K, m.u, m.v)) return;
  const float i_m = kernels::bilinear(c.model_intensity.data, c.model_intensity.stride, m.u, m.v);
  const float gu = kernels::bilinear(c.grad_u.data, c.grad_u.stride, m.u, m.v);
  const float gv = kernels::bilinear(c.grad_v.data, c.grad_v.stride, m.u, m.v);
  if (std::isnan(i_m + gu + gv)) return;
  float J[6];
  const float r = kernels::photometric(c.K, m.p_m, i_m, gu, gv, c.p.gain * i_f, J);
  const float s = 1.0f / c.p.huber_photometric, e = r * s;
  for (float& j : J) j *= s;
  const float w = c.p.weight_photometric * w_z;
  const float w_huber = kernels::huber_weight(e);
  sums.add(J, e, w * w_huber);
  if (c.p.residual_histograms) ne.photometric_residuals.add(std::fabs(r), w_z);
  if (c.p.gain_sums) ne.brightness.add(w_huber, i_f, i_m);
  ne.cost += w * kernels::huber_loss(e);
  ne.sum_sq_photometric += r * r;
  ++ne.photometric_count;
}

/// Association and both residuals of one frame pixel.
FDSLAM_ROW_INLINE void add_pixel(const Context& c, const Float3& p_c, const Float3& n_c, float i_f,
                                 NormalEquations& ne, RowSums& sums) {
  kernels::Match m;
  const bool inlier = kernels::associate(c.T, p_c, n_c, c.K, c.model_points, c.model_normals, c.gates, m);
  ne.on_model += m.on_model;
  if (c.p.normal_spread && m.close) ne.spread.add(p_c.z, m.normal_cos);
  if (!inlier) return;
  ++ne.inliers;
  ne.sum_depth += m.p_m.z;
  float J[6];
  const float r = kernels::point_to_plane(m.p_m, m.q_m, m.n_m, J);
  ne.sum_sq_geometric += r * r;
  if (c.p.weight_geometric > 0.0f) {
    const float s = 1.0f / c.p.huber_geometric, e = r * s;
    for (float& j : J) j *= s;
    const float w_z = kernels::depth_weight(p_c.z, c.p.inverse_depth_power);
    const float w = c.p.weight_geometric * w_z;
    sums.add(J, e, w * kernels::huber_weight(e));
    if (c.p.residual_histograms) ne.geometric_residuals.add(std::fabs(r), w_z);
    ne.cost += w * kernels::huber_loss(e);
  }
  if (c.photometric)
    add_photometric(c, m, i_f, kernels::depth_weight(p_c.z, c.p.photometric_inverse_depth_power), ne, sums);
}

/// One image row's residuals, written once for both row functions below.
FDSLAM_ROW_INLINE void add_row_body(const Context& context, int v, NormalEquations& ne) {
  // A copy that the row's stores cannot alias, so that the compiler keeps the parameters (and 1 / scale)
  // in registers instead of reloading them, and dividing again, after every float store to the sums.
  const Context c = context;
  const float* pts = c.frame_points.data + v * c.frame_points.stride;
  const float* nrm = c.frame_normals.data + v * c.frame_normals.stride;
  const float* ity = c.photometric ? c.frame_intensity.data + v * c.frame_intensity.stride : nullptr;
  RowSums sums;
  for (int u = 0; u < c.width; ++u) {
    const float* p = pts + 3 * u;
    if (std::isnan(p[0])) continue;
    ++ne.valid;
    const float* n = nrm + 3 * u;
    add_pixel(c, {p[0], p[1], p[2]}, {n[0], n[1], n[2]}, ity ? ity[u] : 0.0f, ne, sums);
  }
  sums.flush(ne);
}

void add_row(const Context& c, int v, NormalEquations& ne) {
  add_row_body(c, v, ne);
}

#ifdef FDSLAM_HAVE_AVX2_KERNEL
/// add_row compiled for AVX2 without FMA: the same operations in the same order, so the same bits (the row
/// sums' eight lanes take one instruction instead of two). Precondition: cpu_has_avx2().
__attribute__((target("avx2"))) void add_row_avx2(const Context& c, int v, NormalEquations& ne) {
  add_row_body(c, v, ne);
}
#endif

using RowFunction = void (*)(const Context&, int, NormalEquations&);

RowFunction row_function(bool simd) {
#ifdef FDSLAM_HAVE_AVX2_KERNEL
  if (simd && cpu_has_avx2()) return add_row_avx2;
#endif
  return add_row;
}

Context make_context(const ModelLevel& model, const SurfaceImage& frame, const Pose& T,
                     const LinearizeParams& p) {
  Context c;
  c.T = fdslam::kernels::to_rigid_f(T);
  c.K = fdslam::kernels::to_camera_f(model.surface.camera);
  c.model_points = view(model.surface.points);
  c.model_normals = view(model.surface.normals);
  c.model_intensity = view(model.intensity);
  c.grad_u = view(model.grad_u);
  c.grad_v = view(model.grad_v);
  c.frame_points = view(frame.points);
  c.frame_normals = view(frame.normals);
  c.frame_intensity = view(frame.intensity);
  c.gates = {p.max_distance * p.max_distance, p.min_normal_cos, p.min_normal_cos_by_depth};
  c.p = p;
  c.photometric = p.weight_photometric > 0.0f && !model.intensity.empty() && !frame.intensity.empty();
  c.width = frame.points.cols;
  return c;
}

/// The model's intensity, NaN where it has no point.
cv::Mat masked_intensity(const SurfaceImage& surface) {
  cv::Mat out(surface.intensity.size(), CV_32FC1);
  for (int v = 0; v < out.rows; ++v) {
    const float* i = surface.intensity.ptr<float>(v);
    const cv::Vec3f* p = surface.points.ptr<cv::Vec3f>(v);
    float* o = out.ptr<float>(v);
    for (int u = 0; u < out.cols; ++u) o[u] = std::isnan(p[u][0]) ? kNaN : i[u];
  }
  return out;
}

/// Central difference of `intensity` along (du, dv) (one of them 1, the other 0); NaN where a neighbour or
/// the pixel is NaN / outside.
cv::Mat central_difference(const cv::Mat& intensity, int du, int dv) {
  cv::Mat out(intensity.size(), CV_32FC1, cv::Scalar(kNaN));
  for (int v = dv; v < intensity.rows - dv; ++v) {
    const float* next = intensity.ptr<float>(v + dv);
    const float* prev = intensity.ptr<float>(v - dv);
    float* o = out.ptr<float>(v);
    for (int u = du; u < intensity.cols - du; ++u) o[u] = 0.5f * (next[u + du] - prev[u - du]);
  }
  return out;
}

}  // namespace

void NormalEquations::merge(const NormalEquations& o) {
  for (int i = 0; i < 21; ++i) H[i] += o.H[i];
  for (int i = 0; i < 6; ++i) g[i] += o.g[i];
  cost += o.cost;
  valid += o.valid;
  inliers += o.inliers;
  on_model += o.on_model;
  brightness.merge(o.brightness);
  spread.merge(o.spread);
  geometric_residuals.merge(o.geometric_residuals);
  photometric_residuals.merge(o.photometric_residuals);
  photometric_count += o.photometric_count;
  sum_sq_geometric += o.sum_sq_geometric;
  sum_sq_photometric += o.sum_sq_photometric;
  sum_depth += o.sum_depth;
}

Eigen::Matrix<double, 6, 6> NormalEquations::hessian() const {
  Eigen::Matrix<double, 6, 6> A;
  int k = 0;
  for (int r = 0; r < 6; ++r)
    for (int c = r; c < 6; ++c) A(r, c) = A(c, r) = H[k++];
  return A;
}

Eigen::Matrix<double, 6, 1> NormalEquations::gradient() const {
  return Eigen::Map<const Eigen::Matrix<double, 6, 1>>(g.data());
}

ModelLevel prepare_model_level(const SurfaceImage& surface) {
  ModelLevel m;
  m.surface = surface;
  if (surface.intensity.empty()) return m;
  m.intensity = masked_intensity(surface);  // no point -> no intensity
  m.grad_u = central_difference(m.intensity, 1, 0);
  m.grad_v = central_difference(m.intensity, 0, 1);
  return m;
}

NormalEquations linearize(const ModelLevel& model, const SurfaceImage& frame, const Pose& T_model_camera,
                          const LinearizeParams& params) {
  const Context c = make_context(model, frame, T_model_camera, params);
  const RowFunction row = row_function(params.simd);
  NormalEquations empty;
  empty.geometric_residuals.range = params.max_distance;  // |r| <= |T p_c - q_m| <= the gate
  empty.photometric_residuals.range = kPhotometricHistogramRange;
  return tbb::parallel_reduce(
      tbb::blocked_range<int>(0, frame.points.rows, 4), empty,
      [&](const tbb::blocked_range<int>& rows, NormalEquations ne) {
        for (int v = rows.begin(); v < rows.end(); ++v) row(c, v, ne);
        return ne;
      },
      [](NormalEquations a, const NormalEquations& b) {
        a.merge(b);
        return a;
      });
}

}  // namespace fdslam::odometry
