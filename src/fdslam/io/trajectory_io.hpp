#pragma once
// TUM trajectory format: one pose per line, "timestamp tx ty tz qx qy qz qw", '#' comments.
// p_world = T_world_camera * p_camera, quaternion (qx qy qz qw) is the rotation of T_world_camera.
#include <string>
#include <vector>

#include "fdslam/core/types.hpp"

namespace fdslam::io {

struct StampedPose {
  double timestamp = 0.0;  ///< seconds
  Pose T_world_camera = Pose::Identity();
};

/// Reads a TUM-format trajectory. Strict: throws InputError naming "file:line" for a line without 8
/// numbers, a non-finite value, a zero quaternion, or a timestamp not greater than the one before;
/// and naming the file when it is missing or holds no pose.
std::vector<StampedPose> read_tum_trajectory(const std::string& path);
/// Parses TUM-format text; `source` names it in messages.
std::vector<StampedPose> parse_tum_trajectory(const std::string& text, const std::string& source);

/// A TUM-format trajectory as text: a header comment, then timestamps with 6 decimals, translations and
/// quaternions with 9.
std::string format_tum_trajectory(const std::vector<StampedPose>& poses);
/// Writes format_tum_trajectory(poses). Throws InputError when the file cannot be written.
void write_tum_trajectory(const std::string& path, const std::vector<StampedPose>& poses);

}  // namespace fdslam::io
