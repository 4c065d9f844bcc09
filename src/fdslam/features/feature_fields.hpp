#pragma once
// The fields of the ORB extraction and of the feature map, with their bounds (core/config_fields.hpp):
// pipeline.backend.orb and place.orb, and pipeline.backend's association, culling, refinement and
// loop_fusion in the YAML.
#include <string>

#include "fdslam/core/config_fields.hpp"
#include "fdslam/features/feature_map.hpp"
#include "fdslam/features/orb_features.hpp"
#include "fdslam/features/pose_refinement.hpp"

namespace fdslam::features {

template <class Io>
void visit(Io& io, OrbConfig& c) {
  io.field("num_features", c.num_features, at_least(1));
  io.field("scale_factor", c.scale_factor, above(1.0));
  io.field("levels", c.levels, in_range(1, 32));
  io.field("fast_threshold", c.fast_threshold, in_range(1, 255));
  io.field("edge_threshold", c.edge_threshold, non_negative);
  io.field("max_depth_spread", c.max_depth_spread, positive);
}

/// A search pass's keys start with `prefix` ("coarse_", "fine_", "" for the loop fusion's).
template <class Io>
void visit(Io& io, SearchPass& c, const std::string& prefix) {
  io.field(prefix + "radius_px", c.radius_px, positive);
  io.field(prefix + "max_hamming", c.max_hamming, in_range(0, 256));  // of 256 bits
  io.field(prefix + "max_ratio", c.max_ratio, in_range(above(0.0), 1.0));
}

template <class Io>
void visit(Io& io, AssociationConfig& c) {
  visit(io, c.coarse, "coarse_");
  visit(io, c.fine, "fine_");
  io.field("max_point_distance", c.max_point_distance, positive);
  io.field("max_neighbours", c.max_neighbours, non_negative);
  io.field("neighbour_radius", c.neighbour_radius, positive);
  io.field("neighbour_max_angle_deg", c.neighbour_max_angle_deg, in_range(above(0.0), 180.0));
}

template <class Io>
void visit(Io& io, CullingConfig& c) {
  io.field("min_visible", c.min_visible, at_least(1));
  io.field("min_found_ratio", c.min_found_ratio, fraction);
}

/// depth_sigma_factor is not configured here: the back-end sets it from pipeline.backend.ba's.
template <class Io>
void visit(Io& io, RefinementConfig& c) {
  io.field("rounds", c.rounds, at_least(1));
  io.field("iterations", c.iterations, at_least(1));
  io.field("chi2_mono", c.chi2_mono, positive);
  io.field("chi2_rgbd", c.chi2_rgbd, positive);
  io.field("min_inliers", c.min_inliers, at_least(1));
  internal(io, "depth_sigma_factor", c.depth_sigma_factor, positive);
}

template <class Io>
void visit(Io& io, LoopFusionConfig& c) {
  visit(io, c.search, "");
  io.field("max_point_distance", c.max_point_distance, positive);
  io.field("neighbours", c.neighbours, non_negative);
}

/// Sections of the enclosing mapping (pipeline.backend), in the YAML's order.
template <class Io>
void visit(Io& io, FeatureMapConfig& c) {
  io.section("association", [&](auto& s) { visit(s, c.association); });
  io.section("culling", [&](auto& s) { visit(s, c.culling); });
  io.section("refinement", [&](auto& s) { visit(s, c.refinement); });
  io.section("loop_fusion", [&](auto& s) { visit(s, c.loop_fusion); });
}

}  // namespace fdslam::features
