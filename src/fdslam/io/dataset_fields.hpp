#pragma once
// A data set's fields (core/config_fields.hpp): dataset.* in the YAML. The values are checked where the data
// set is opened, against what its files say.
#include "fdslam/core/camera_fields.hpp"
#include "fdslam/core/config_fields.hpp"
#include "fdslam/io/dataset.hpp"

namespace fdslam::io {

template <class Io>
void visit(Io& io, DatasetConfig& c) {
  named(
      io, "layout", c.layout, [](Layout l) { return to_string(l); }, parse_layout);
  named(
      io, "camera_preset", c.camera_preset, [](CameraPreset p) { return to_string(p); }, parse_camera_preset);
  visit_intrinsics(io, c.intrinsics);
  visit_distortion(io, c.distortion);
  io.optional("depth_correction", c.depth_correction);
  io.optional("depth_scale", c.depth_scale);
  io.field("max_time_difference", c.max_time_difference);
  io.optional("colour_registered", c.colour_registered);
}

}  // namespace fdslam::io
