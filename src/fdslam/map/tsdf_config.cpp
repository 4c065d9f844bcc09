#include "fdslam/map/tsdf_config.hpp"

#include <cmath>
#include <sstream>

#include "fdslam/core/error.hpp"

namespace fdslam::map {

void TsdfConfig::validate(const std::string& what) const {
  std::ostringstream problem;
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(voxel_size))
    problem << "voxel_size must be positive (got " << voxel_size << ")";
  else if (!positive(truncation) || truncation < 2.0 * voxel_size)
    problem << "truncation must be >= 2 * voxel_size (got " << truncation << " with voxel_size " << voxel_size
            << ")";
  else if (!positive(max_weight) || max_weight > 255.0)
    problem << "max_weight must be in (0, 255] (got " << max_weight << ")";
  else if (!positive(min_depth) || !positive(max_depth) || min_depth >= max_depth)
    problem << "need 0 < min_depth < max_depth (got " << min_depth << ", " << max_depth << ")";
  else if (!positive(raycast_max_depth) || raycast_max_depth <= min_depth)
    problem << "raycast_max_depth must exceed min_depth (got " << raycast_max_depth << ")";
  else if (!positive(raycast_step_factor) || raycast_step_factor > 1.0)
    problem << "raycast_step_factor must be in (0, 1] (got " << raycast_step_factor << ")";
  else if (depth_weight_power < 0 || depth_weight_power > 4)
    problem << "depth_weight_power must be an integer in [0, 4] (got " << depth_weight_power << ")";
  else if (!positive(depth_weight_near))
    problem << "depth_weight_near must be positive (got " << depth_weight_near << ")";
  else if (initial_blocks < 1)
    problem << "initial_blocks must be positive (got " << initial_blocks << ")";
  if (!problem.str().empty()) throw InputError(what + ": " + problem.str());
}

}  // namespace fdslam::map
