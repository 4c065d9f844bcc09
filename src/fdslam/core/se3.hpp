#pragma once
// SE(3) helpers on Eigen types. Quaternions in files follow TUM's order: qx qy qz qw.
#include "fdslam/core/types.hpp"

namespace fdslam {

/// Pose from a translation and a (not necessarily unit) quaternion; the quaternion is normalised.
Pose pose_from_tq(const Vec3& t, const Quat& q);
/// Rotation angle of a rotation matrix in radians, robust near 0 and pi: acos(clamp((trace - 1) / 2)).
double rotation_angle(const Mat3& R);
/// True when T moves by at most `metres` and turns by at most `degrees`.
bool within(const Pose& T, double metres, double degrees);
/// so(3) exponential (Rodrigues) and logarithm.
Mat3 so3_exp(const Vec3& omega);
Vec3 so3_log(const Mat3& R);
/// Nearest rotation matrix (SVD projection), for matrices read from files that are orthonormal only
/// approximately (7-Scenes poses are ~5e-5 off).
Mat3 orthonormalize(const Mat3& R);
/// True when every entry is finite.
bool is_finite(const Pose& T);

}  // namespace fdslam
