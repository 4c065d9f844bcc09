#pragma once
// A camera's fields as configs hold them (core/config_fields.hpp): intrinsics as [fx, fy, cx, cy] and
// distortion as [k1, k2, p1, p2, k3], each or null. Their checks are the camera's own
// (PinholeCamera::validate, Distortion::validate), made where the camera is used.
#include <array>
#include <optional>

#include "fdslam/core/camera.hpp"

namespace fdslam {

template <class Io>
void visit_intrinsics(Io& io, std::optional<PinholeCamera>& camera) {
  std::optional<std::array<double, 4>> k;
  if (camera) k = std::array<double, 4>{camera->fx, camera->fy, camera->cx, camera->cy};
  io.optional("intrinsics", k);
  if (!k) return;
  if (!camera) camera = PinholeCamera{};
  camera->fx = (*k)[0];
  camera->fy = (*k)[1];
  camera->cx = (*k)[2];
  camera->cy = (*k)[3];
}

template <class Io>
void visit_distortion(Io& io, std::optional<Distortion>& d) {
  std::optional<std::array<double, 5>> k;
  if (d) k = d->coefficients();
  io.optional("distortion", k);
  if (k) d = Distortion::from(*k);
}

}  // namespace fdslam
