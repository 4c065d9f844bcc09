#pragma once
// TsdfConfig's fields, with their bounds (core/config_fields.hpp): pipeline.tsdf in the YAML, the depth
// weight in pipeline.experimental.
#include "fdslam/core/config_fields.hpp"
#include "fdslam/map/tsdf_config.hpp"

namespace fdslam::map {

template <class Io>
void visit(Io& io, TsdfConfig& c) {
  io.field("voxel_size", c.voxel_size, positive);
  io.field("truncation", c.truncation, positive);
  // A zero crossing needs observed voxels on both sides.
  io.check(c.truncation >= 2.0 * c.voxel_size, "truncation",
           text("must be >= 2 * voxel_size (got ", c.truncation, " with voxel_size ", c.voxel_size, ")"));
  io.field("max_weight", c.max_weight, in_range(above(0.0), 255.0));  // weights are stored in a byte
  io.field("min_depth", c.min_depth, positive);
  io.field("max_depth", c.max_depth, positive);
  io.check(c.min_depth < c.max_depth, "min_depth",
           text("must be below max_depth (got ", c.min_depth, ", ", c.max_depth, ")"));
  io.field("raycast_max_depth", c.raycast_max_depth, positive);
  io.check(c.raycast_max_depth > c.min_depth, "raycast_max_depth",
           text("must exceed min_depth (got ", c.raycast_max_depth, ")"));
  io.field("raycast_step_factor", c.raycast_step_factor, in_range(above(0.0), 1.0));
  io.field("simd", c.simd);
  io.field("initial_blocks", c.initial_blocks, at_least(1));
}

/// The depth weight, measured and left off (pipeline.experimental).
template <class Io>
void visit_experimental(Io& io, TsdfConfig& c) {
  io.field("depth_weight_power", c.depth_weight_power, in_range(0, 4));
  io.field("depth_weight_near", c.depth_weight_near, positive);
}

/// Both lists: every field of a TsdfConfig.
template <class Io>
void visit_all(Io& io, TsdfConfig& c) {
  visit(io, c);
  visit_experimental(io, c);
}

}  // namespace fdslam::map
