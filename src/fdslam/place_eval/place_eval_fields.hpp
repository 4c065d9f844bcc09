#pragma once
// The place benchmarks' fields, with their bounds (core/config_fields.hpp): place.* and fragments.* in the
// YAML, and the retrieval benchmark's (set in code).
#include "fdslam/core/config_fields.hpp"
#include "fdslam/features/feature_fields.hpp"
#include "fdslam/place/place_fields.hpp"
#include "fdslam/place_eval/fragment_dataset.hpp"
#include "fdslam/place_eval/place_config.hpp"
#include "fdslam/place_eval/retrieval_benchmark.hpp"
#include "fdslam/registration/registration_fields.hpp"

namespace fdslam::eval {

template <class Io>
void visit(Io& io, FragmentConfig& c) {
  io.field("frames_per_fragment", c.frames_per_fragment, at_least(1));
  io.section("cloud", [&](auto& s) { place::visit(s, c.cloud); });
}

template <class Io>
void visit(Io& io, RetrievalConfig& c) {
  io.field("alpha", c.alpha, in_range(above(0.0), 1.0));
  io.field("skip_adjacent", c.skip_adjacent);
  io.field("timing_size", c.timing_size, at_least(1));
}

template <class Io>
void visit(Io& io, PlaceConfig& c) {
  io.section("ransac", [&](auto& s) { registration::visit(s, c.ransac); });
  io.section("match", [&](auto& s) { registration::visit(s, c.match); });
  io.section("orb", [&](auto& s) { features::visit(s, c.orb); });
  io.section("fpfh", [&](auto& s) {
    s.field("voxel", c.fpfh.voxel);
    s.field("normal_radius", c.fpfh.normal_radius);
    s.field("feature_radius", c.fpfh.feature_radius);
    s.field("max_depth", c.fpfh.max_depth);
  });
}

}  // namespace fdslam::eval
