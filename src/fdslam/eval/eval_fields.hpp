#pragma once
// The evaluation's fields, with their bounds (core/config_fields.hpp): eval.* in the YAML.
#include "fdslam/core/config_fields.hpp"
#include "fdslam/eval/covisibility.hpp"
#include "fdslam/eval/reconstruction_error.hpp"
#include "fdslam/eval/reloc_protocol.hpp"
#include "fdslam/eval/trajectory_error.hpp"

namespace fdslam::eval {

template <class Io>
void visit(Io& io, AteConfig& c) {
  io.field("max_time_difference", c.max_time_difference);
  io.field("offset", c.offset);
  io.field("scale", c.scale);
  io.field("estimate_scale", c.estimate_scale);
}

template <class Io>
void visit(Io& io, RpeConfig& c) {
  io.field("delta", c.delta);
  named(
      io, "delta_unit", c.unit, [](DeltaUnit u) { return to_string(u); }, parse_delta_unit);
  io.field("offset", c.offset);
  io.field("scale", c.scale);
}

template <class Io>
void visit(Io& io, ReconstructionConfig& c) {
  io.field("samples", c.samples);
  io.field("completeness_threshold", c.completeness_threshold);
  io.field("seed", c.seed);
}

template <class Io>
void visit(Io& io, CovisibilityConfig& c) {
  io.field("alpha", c.alpha, in_range(above(0.0), 1.0));
  io.field("depth_tolerance", c.depth_tolerance, positive);  // m
  io.field("cell", c.cell, at_least(1));                     // px
}

template <class Io>
void visit(Io& io, RelocProtocol& c) {
  io.field("min_rotation", c.min_rotation, non_negative);  // the selection thresholds
  io.field("min_translation", c.min_translation, non_negative);
  io.field("success_rotation", c.success_rotation, positive);
  io.field("success_translation", c.success_translation, positive);
  io.field("max_pairs", c.max_pairs, at_least(1));
  io.field("seed", c.seed);
  io.section("covisibility", [&](auto& s) { visit(s, c.covisibility); });
}

}  // namespace fdslam::eval
