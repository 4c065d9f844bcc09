#pragma once
// SE(3) on Eigen types: the one home of the project's pose maths. Quaternions in files follow TUM's order:
// qx qy qz qw.
//
// One rule keeps rotations on SO(3): a product of poses that is kept (a stored pose, or one that later
// products chain from) is formed by compose(), which projects the rotation back; rounding then never
// accumulates over long chains. Poses read from files are projected by orthonormalize() once.
#include "fdslam/core/types.hpp"

namespace fdslam {

/// Pose from a translation and a (not necessarily unit) quaternion; the quaternion is normalised.
Pose pose_from_tq(const Vec3& t, const Quat& q);
/// Rotation angle of a rotation matrix in radians, robust near 0 and pi: acos(clamp((trace - 1) / 2)).
double rotation_angle(const Mat3& R);
/// True when T moves by at most `metres` and turns by at most `degrees`.
bool within(const Pose& T, double metres, double degrees);
/// How far pose b is from pose a: the translation and rotation angle of a^-1 b.
struct PoseError {
  double translation = 0.0;   ///< m
  double rotation_deg = 0.0;  ///< degrees
};
PoseError pose_error(const Pose& a, const Pose& b);
/// so(3) exponential (Rodrigues) and logarithm.
Mat3 so3_exp(const Vec3& omega);
Vec3 so3_log(const Mat3& R);
/// SE(3) exponential of the twist xi = (upsilon, omega): exp(xi) = [R, V upsilon] with R = so3_exp(omega)
/// and V the left Jacobian of SO(3) (Barfoot, State Estimation for Robotics, Eq. 7.86).
Pose se3_exp(const Vec6& xi);
/// a * b with its rotation projected onto SO(3) (orthonormalize): the rule above.
Pose compose(const Pose& a, const Pose& b);
/// Nearest rotation matrix (SVD projection), for matrices read from files that are orthonormal only
/// approximately (7-Scenes poses are ~5e-5 off).
Mat3 orthonormalize(const Mat3& R);
/// T with its rotation projected onto SO(3) (orthonormalize), for poses from outside (files, a solver).
Pose orthonormalize(const Pose& T);
/// True when every entry is finite.
bool is_finite(const Pose& T);

}  // namespace fdslam
