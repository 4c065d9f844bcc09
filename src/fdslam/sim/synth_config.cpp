#include "fdslam/sim/synth_config.hpp"

#include <cmath>

#include "fdslam/core/error.hpp"

namespace fdslam::sim {

PinholeCamera SynthConfig::camera() const {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  if (intrinsics) {
    c.fx = intrinsics->fx;
    c.fy = intrinsics->fy;
    c.cx = intrinsics->cx;
    c.cy = intrinsics->cy;
  } else {
    c.fx = c.fy = 525.0 * width / 640.0;
    c.cx = (width - 1) / 2.0;
    c.cy = (height - 1) / 2.0;
  }
  return c;
}

void SynthConfig::validate() const {
  if (frames == 0) throw InputError("synth: frames must be at least 1");
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw InputError("synth: image size " + std::to_string(width) + "x" + std::to_string(height) +
                     " is out of range (1..16384)");
  camera().validate("synth");
  distortion.validate("synth");
  camera_effects.validate("synth");
  if (!(fps > 0.0) || !std::isfinite(fps)) throw InputError("synth: fps must be positive");
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale))
    throw InputError("synth: depth_scale must be positive");
  if (!std::isfinite(start_time) || start_time < 0.0) throw InputError("synth: start_time must be >= 0");
  if (scene == SceneKind::Random) random.validate("synth.random");
  if (scene == SceneKind::Building) building.validate("synth.building");
  if (blackout_end < blackout_begin || blackout_end > frames)
    throw InputError("synth: the blackout [" + std::to_string(blackout_begin) + ", " +
                     std::to_string(blackout_end) + ") must be a range within the " + std::to_string(frames) +
                     " frames");
}

}  // namespace fdslam::sim
