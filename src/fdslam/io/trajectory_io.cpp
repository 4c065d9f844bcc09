#include "fdslam/io/trajectory_io.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/io/text_parse.hpp"

namespace fdslam::io {

std::vector<StampedPose> parse_tum_trajectory(const std::string& text, const std::string& source) {
  std::vector<StampedPose> poses;
  for_each_data_line(text, [&](const std::string& line, std::size_t line_number) {
    const auto fields = split_fields(line);
    if (fields.size() != 8)
      throw InputError(where(source, line_number) +
                       ": expected 8 values 'timestamp tx ty tz qx qy qz qw', found " +
                       std::to_string(fields.size()));
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!parse_double(fields[i], v[i]))
        throw InputError(where(source, line_number) + ": '" + std::string(fields[i]) + "' is not a number");
      if (!std::isfinite(v[i]))
        throw InputError(where(source, line_number) + ": non-finite value (NaN or inf) in pose");
    }
    const Quat q(v[7], v[4], v[5], v[6]);  // Eigen order: w, x, y, z
    if (q.norm() < 1e-9) throw InputError(where(source, line_number) + ": quaternion is zero");
    if (!std::isfinite(q.squaredNorm()))  // normalising would give a zero quaternion, i.e. a silent identity
      throw InputError(where(source, line_number) + ": quaternion is too large to normalise");
    if (!poses.empty() && v[0] <= poses.back().timestamp)
      throw InputError(where(source, line_number) + ": timestamp " + std::string(fields[0]) +
                       " is not greater than the previous one (timestamps must increase)");
    poses.push_back({v[0], pose_from_tq(Vec3(v[1], v[2], v[3]), q)});
  });
  if (poses.empty()) throw InputError(source + ": no pose found (empty trajectory file)");
  return poses;
}

std::vector<StampedPose> read_tum_trajectory(const std::string& path) {
  return parse_tum_trajectory(read_text_file(path), path);
}

std::string format_tum_trajectory(const std::vector<StampedPose>& poses) {
  std::string text = "# timestamp tx ty tz qx qy qz qw\n";
  char buffer[256];
  for (const auto& p : poses) {
    const Quat q(p.T_world_camera.linear());
    const Vec3 t = p.T_world_camera.translation();
    std::snprintf(buffer, sizeof(buffer), "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.timestamp, t.x(),
                  t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    text += buffer;
  }
  return text;
}

void write_tum_trajectory(const std::string& path, const std::vector<StampedPose>& poses) {
  write_text_file(path, format_tum_trajectory(poses));
}

}  // namespace fdslam::io
