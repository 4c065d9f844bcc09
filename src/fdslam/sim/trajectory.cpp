#include "fdslam/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fdslam/core/error.hpp"

namespace fdslam::sim {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kArcSamples = 20000;

/// C2 step from 0 (x <= 0) to 1 (x >= 1).
double smootherstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (x * 6.0 - 15.0) + 10.0);
}

}  // namespace

Pose camera_pose(const Vec3& position, double yaw, double pitch, double roll) {
  const Vec3 forward(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  const Vec3 right0 = forward.cross(Vec3::UnitZ()).normalized();
  const Vec3 down0 = forward.cross(right0);
  const Vec3 right = std::cos(roll) * right0 + std::sin(roll) * down0;
  const Vec3 down = forward.cross(right);
  Pose T = Pose::Identity();
  T.linear().col(0) = right;
  T.linear().col(1) = down;
  T.linear().col(2) = forward;
  T.translation() = position;
  return T;
}

Pose look_at(const Vec3& position, const Vec3& target) {
  const Vec3 d = (target - position).normalized();
  return camera_pose(position, std::atan2(d.y(), d.x()), std::asin(std::clamp(d.z(), -1.0, 1.0)));
}

LoopTrajectory::LoopTrajectory(const LoopShape& shape) : shape_(shape) {
  cumulative_.resize(kArcSamples + 1);
  cumulative_[0] = 0.0;
  Vec3 previous = curve(0.0);
  for (int i = 1; i <= kArcSamples; ++i) {
    const Vec3 p = curve(static_cast<double>(i) / kArcSamples);
    cumulative_[i] = cumulative_[i - 1] + (p - previous).norm();
    previous = p;
  }
}

Vec3 LoopTrajectory::curve(double u) const {
  const double theta = kTwoPi * u;
  const Vec2& ab = shape_.semi_axes;
  Vec2 p = shape_.centre + Vec2(ab.x() * std::cos(theta), ab.y() * std::sin(theta));
  const Vec2 tangent = Vec2(-ab.x() * std::sin(theta), ab.y() * std::cos(theta)).normalized();
  const Vec2 inward(-tangent.y(), tangent.x());  // left of the counter-clockwise motion
  for (double u0 : shape_.loop_at) {
    const double x = (u - u0) / shape_.loop_span + 0.5;
    if (x <= 0.0 || x >= 1.0) continue;
    const double psi = kTwoPi * smootherstep(x);  // a full circle, starting and ending at rest
    p += shape_.loop_radius * (std::sin(psi) * tangent + (1.0 - std::cos(psi)) * inward);
  }
  const double z = shape_.height + shape_.height_amplitude * std::sin(2.0 * theta + 0.3) +
                   0.3 * shape_.height_amplitude * std::sin(5.0 * theta + 1.0);
  return {p.x(), p.y(), z};
}

double parameter_at_arc_length(const std::vector<double>& cumulative, double s) {
  const double target = std::clamp(s, 0.0, 1.0) * cumulative.back();
  const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), target);
  if (it == cumulative.begin()) return 0.0;
  if (it == cumulative.end()) return 1.0;
  const auto i = static_cast<double>(it - cumulative.begin());
  const double before = *(it - 1), after = *it;
  const double fraction = after > before ? (target - before) / (after - before) : 0.0;
  return (i - 1.0 + fraction) / static_cast<double>(cumulative.size() - 1);
}

std::vector<Pose> sample_frames(std::size_t frames, const std::function<Pose(double)>& pose) {
  if (frames == 0) throw InputError("synth: frames must be at least 1");
  std::vector<Pose> poses(frames);
  const double last = frames > 1 ? static_cast<double>(frames - 1) : 1.0;
  for (std::size_t i = 0; i < frames; ++i) poses[i] = pose(static_cast<double>(i) / last);
  return poses;
}

double LoopTrajectory::parameter_at(double s) const {
  return parameter_at_arc_length(cumulative_, s);
}

Vec3 LoopTrajectory::position(double s) const {
  return curve(parameter_at(s));
}

Pose LoopTrajectory::pose(double s) const {
  s = std::clamp(s, 0.0, 1.0);
  const double yaw = kTwoPi * s + shape_.yaw_offset + shape_.yaw_wobble * std::sin(2.0 * kTwoPi * s);
  const double pitch = shape_.pitch + shape_.pitch_wobble * std::sin(3.0 * kTwoPi * s + 0.5);
  const double roll = shape_.roll_wobble * std::sin(4.0 * kTwoPi * s);
  return camera_pose(position(s), yaw, pitch, roll);
}

std::vector<Pose> trajectory(const SynthConfig& config, const LoopShape& shape) {
  const LoopTrajectory loop(shape);
  return sample_frames(config.frames, [&](double s) { return loop.pose(s); });
}

}  // namespace fdslam::sim
