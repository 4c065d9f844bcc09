#include "fdslam/sim/synth_config.hpp"

#include "fdslam/sim/synth_fields.hpp"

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
  validate_fields("synth", *this);
  camera().validate("synth");  // the camera and lens, as any camera's
  distortion.validate("synth");
}

}  // namespace fdslam::sim
