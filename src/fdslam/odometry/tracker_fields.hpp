#pragma once
// The tracker's fields, with their bounds (core/config_fields.hpp): pipeline.tracker in the YAML, the
// switches measured and left off in pipeline.experimental, the wide search in
// pipeline.experimental.wide_search.
#include <algorithm>
#include <cstddef>

#include "fdslam/core/config_fields.hpp"
#include "fdslam/odometry/residual_scale.hpp"
#include "fdslam/odometry/tracker.hpp"

namespace fdslam::odometry {

template <class Io>
void visit(Io& io, ResidualScaleConfig& c) {
  io.field("huber_k", c.huber_k, positive);
  io.field("min_geometric", c.min_geometric, positive);
  io.field("min_photometric", c.min_photometric, positive);
  io.field("min_samples", c.min_samples);
}

template <class Io>
void visit(Io& io, TrackerConfig& c) {
  io.field("levels", c.levels, in_range(1, kMaxLevels));
  io.array("iterations", c.iterations, static_cast<std::size_t>(std::max(0, std::min(c.levels, kMaxLevels))),
           at_least(1));
  io.field("geometric_weight", c.geometric_weight, non_negative);
  io.field("photometric_weight", c.photometric_weight, non_negative);
  io.check(c.geometric_weight != 0.0 || c.photometric_weight != 0.0, "photometric_weight",
           "and geometric_weight are both 0 (one term at least must count)");
  io.field("photometric_level_factor", c.photometric_level_factor, in_range(above(0.0), 1.0));
  io.field("huber_geometric", c.huber_geometric, positive);
  io.field("huber_photometric", c.huber_photometric, positive);
  io.field("inverse_depth_power", c.inverse_depth_power, non_negative);
  io.field("photometric_inverse_depth_power", c.photometric_inverse_depth_power, non_negative);
  io.field("max_correspondence_distance", c.max_correspondence_distance, positive);
  io.field("coarse_distance_factor", c.coarse_distance_factor, at_least(1.0));
  io.field("max_normal_angle_deg", c.max_normal_angle_deg, in_range(above(0.0), 180.0));
  io.field("coarse_normal_angle_factor", c.coarse_normal_angle_factor, at_least(1.0));
  io.field("widen_normal_gate", c.widen_normal_gate);
  io.field("normal_spread_factor", c.normal_spread_factor, positive);
  io.field("max_widened_normal_angle_deg", c.max_widened_normal_angle_deg, in_range(above(0.0), 180.0));
  io.field("convergence_translation", c.convergence_translation);
  io.field("convergence_rotation", c.convergence_rotation);
  io.field("min_inliers", c.min_inliers);
  io.field("min_inlier_fraction", c.min_inlier_fraction);
  io.field("max_geometric_rmse", c.max_geometric_rmse);
  io.field("max_photometric_rmse", c.max_photometric_rmse);
  io.field("max_condition_number", c.max_condition_number);
  io.field("max_translation_from_guess", c.max_translation_from_guess);
  io.field("max_rotation_from_guess_deg", c.max_rotation_from_guess_deg);
}

/// The switches measured and left at their values (pipeline.experimental; docs/records/camera.md and
/// tracker.md).
template <class Io>
void visit_experimental(Io& io, TrackerConfig& c) {
  io.field("photometric_affine", c.photometric_affine);
  io.field("robust_term_scales", c.robust_term_scales);
  io.section("residual_scale", [&](auto& s) { visit(s, c.residual_scale); });
}

/// Both lists: every field of a TrackerConfig.
template <class Io>
void visit_all(Io& io, TrackerConfig& c) {
  visit(io, c);
  visit_experimental(io, c);
}

template <class Io>
void visit(Io& io, WideSearchConfig& c) {
  io.field("enabled", c.enabled);
  io.field("translation_step", c.translation_step, positive);
  io.field("rotation_step_deg", c.rotation_step_deg, in_range(above(0.0), below(90.0)));
  io.field("rings", c.rings, in_range(1, 10));
  io.field("gate_factor", c.gate_factor, at_least(1.0));
}

}  // namespace fdslam::odometry
