// Input checks of bundle_adjustment.hpp: every message names the element and the problem.
#include <cmath>
#include <string>

#include "fdslam/backend/backend_fields.hpp"
#include "fdslam/backend/bundle_adjustment.hpp"
#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"

namespace fdslam::backend {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw InputError("bundle adjustment: " + what);
}

std::string range(int index, std::size_t size) {
  return "index " + std::to_string(index) + " out of range [0, " + std::to_string(size) + ")";
}

bool in_range(int index, std::size_t size) {
  return index >= 0 && static_cast<std::size_t>(index) < size;
}

void check_pose(const Pose& T, const std::string& what) {
  if (!is_finite(T)) fail(what + " is not finite");
  const Mat3 R = T.linear();
  if (!((R.transpose() * R - Mat3::Identity()).norm() < 1e-6) || !(R.determinant() > 0.0))
    fail(what + " has a rotation that is not orthonormal");
}

void check_sizes(const BaProblem& p) {
  if (p.keyframe_fixed.size() != p.T_world_keyframe.size())
    fail("keyframe_fixed has " + std::to_string(p.keyframe_fixed.size()) + " entries, T_world_keyframe " +
         std::to_string(p.T_world_keyframe.size()));
  if (!p.point_fixed.empty() && p.point_fixed.size() != p.p_world.size())
    fail("point_fixed has " + std::to_string(p.point_fixed.size()) + " entries, p_world " +
         std::to_string(p.p_world.size()) + " (empty = none fixed)");
}

void check_variables(const BaProblem& p) {
  bool any_fixed = false;
  for (std::size_t k = 0; k < p.T_world_keyframe.size(); ++k) {
    check_pose(p.T_world_keyframe[k], "T_world_keyframe[" + std::to_string(k) + "]");
    any_fixed = any_fixed || p.keyframe_fixed[k];
  }
  if (!p.T_world_keyframe.empty() && !any_fixed) fail("no keyframe is fixed (the gauge needs one)");
  for (std::size_t i = 0; i < p.p_world.size(); ++i)
    if (!p.p_world[i].allFinite()) fail("p_world[" + std::to_string(i) + "] is not finite");
}

void check_observation(const BaProblem& p, std::size_t i) {
  const Observation& o = p.observations[i];
  const std::string what = "observation " + std::to_string(i) + ": ";
  if (!in_range(o.keyframe, p.T_world_keyframe.size()))
    fail(what + "keyframe " + range(o.keyframe, p.T_world_keyframe.size()));
  if (!in_range(o.point, p.p_world.size())) fail(what + "point " + range(o.point, p.p_world.size()));
  if (!o.pixel.allFinite()) fail(what + "pixel is not finite");
  if (!std::isfinite(o.depth)) fail(what + "depth is not finite (use 0 for none)");
  if (!(o.sigma_px > 0.0) || !std::isfinite(o.sigma_px)) fail(what + "sigma_px must be finite and > 0");
}

void check_relative(const BaProblem& p, std::size_t i) {
  const RelativePoseConstraint& c = p.relative_poses[i];
  const std::string what = "relative pose " + std::to_string(i) + ": ";
  const std::size_t n = p.T_world_keyframe.size();
  if (!in_range(c.from, n)) fail(what + "from " + range(c.from, n));
  if (!in_range(c.to, n)) fail(what + "to " + range(c.to, n));
  if (c.from == c.to) fail(what + "from and to are the same keyframe " + std::to_string(c.from));
  check_pose(c.T_from_to, what + "T_from_to");
  const bool ok_t = c.sigma_translation > 0.0 && std::isfinite(c.sigma_translation);
  if (!ok_t || !(c.sigma_rotation > 0.0) || !std::isfinite(c.sigma_rotation))
    fail(what + "sigmas must be finite and > 0");
  if (!(c.robust_scale >= 0.0) || !std::isfinite(c.robust_scale)) fail(what + "robust_scale must be finite and >= 0");
}

}  // namespace

void validate(const BaProblem& p) {
  p.camera.validate("bundle adjustment camera");
  check_sizes(p);
  check_variables(p);
  for (std::size_t i = 0; i < p.observations.size(); ++i) check_observation(p, i);
  for (std::size_t i = 0; i < p.relative_poses.size(); ++i) check_relative(p, i);
}

void BaConfig::validate() const {
  validate_fields("bundle adjustment config", *this);
}

}  // namespace fdslam::backend
