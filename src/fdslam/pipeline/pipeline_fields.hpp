#pragma once
// The pipeline's fields, with their bounds (core/config_fields.hpp): pipeline.* in the YAML, in its order.
#include <string>

#include "fdslam/backend/backend_fields.hpp"
#include "fdslam/core/config_fields.hpp"
#include "fdslam/map/tsdf_fields.hpp"
#include "fdslam/odometry/tracker_fields.hpp"
#include "fdslam/pipeline/config.hpp"

namespace fdslam::pipeline {

template <class Io>
void visit(Io& io, ModelRefreshConfig& c) {
  io.field("max_frames", c.max_frames, at_least(1));
  io.field("max_translation", c.max_translation, non_negative);
  io.field("max_rotation_deg", c.max_rotation_deg, non_negative);
}

template <class Io>
void visit(Io& io, SubmapConfig& c) {
  io.field("max_translation", c.max_translation, positive);
  io.field("max_rotation_deg", c.max_rotation_deg, positive);
  io.field("handover_frames", c.handover_frames, non_negative);
  io.field("handover_min_coverage", c.handover_min_coverage, fraction);
}

template <class Io>
void visit(Io& io, MapMemoryConfig& c) {
  io.field("compact", c.compact);
  io.field("budget_mb", c.budget_mb, non_negative);  // 0: never spill to disk
  io.field("keep_recent", c.keep_recent, non_negative);
  io.field("spill_folder", c.spill_folder);
}

template <class Io>
void visit(Io& io, OdometryBound& c) {
  io.field("translation", c.translation, non_negative);
  io.field("translation_per_metre", c.translation_per_metre, non_negative);
  io.field("rotation_deg", c.rotation_deg, non_negative);
  io.field("rotation_deg_per_metre", c.rotation_deg_per_metre, non_negative);
}

template <class Io>
void visit(Io& io, LoopAlignmentConfig& c) {
  io.field("enabled", c.enabled);
  io.field("max_distance", c.max_distance, positive);
  io.field("max_angle_deg", c.max_angle_deg, in_range(above(0.0), 180.0));
  io.field("sigma_translation", c.sigma_translation, positive);
  io.field("sigma_rotation", c.sigma_rotation, positive);
  io.field("robust_scale", c.robust_scale, non_negative);  // 0: no robust loss
  io.section("odometry_bound", [&](auto& s) { visit(s, c.odometry); });
}

/// Fault injection (pipeline.experimental.inject_loops; scripts/hard_cases.sh).
template <class Io>
void visit(Io& io, LoopInjection& c) {
  io.field("every", c.every, non_negative);
  io.field("translation", c.translation, non_negative);
  io.field("rotation_deg", c.rotation_deg, non_negative);
  io.field("skip_verification", c.skip_verification);
}

/// Every field of a LoopAlignmentConfig: its own and the injection's (pipeline.experimental.inject_loops).
template <class Io>
void visit_all(Io& io, LoopAlignmentConfig& c) {
  visit(io, c);
  io.section("inject_loops", [&](auto& s) { visit(s, c.inject); });
}

template <class Io>
void visit(Io& io, FeatureGuessConfig& c) {
  io.field("enabled", c.enabled);
  io.field("check_translation", c.check_translation, positive);
  io.field("check_rotation_deg", c.check_rotation_deg, positive);
  io.field("agree_translation", c.agree_translation, positive);
  io.field("agree_rotation_deg", c.agree_rotation_deg, positive);
  io.field("unconfirmed_min_fraction", c.unconfirmed_min_fraction, fraction);
  io.field("informative_keypoints", c.informative_keypoints);
  io.field("min_inliers", c.min_inliers, at_least(3));
  io.field("inlier_threshold", c.inlier_threshold, positive);
  io.field("max_hamming", c.max_hamming, in_range(1, 256));  // of 256 bits
}

template <class Io>
void visit(Io& io, PlaceRecognitionConfig& c) {
  io.field("enabled", c.enabled);
  io.field("model", c.model);
  io.field("max_points", c.cloud.max_points, at_least(1));  // the sub-map cloud's budget
  io.field("candidates", c.candidates, at_least(1));
  io.field("skip_recent", c.skip_recent, at_least(1));
  io.field("min_inliers", c.min_inliers, at_least(3));
  io.field("inlier_threshold", c.inlier_threshold, positive);
}

/// Keys of the enclosing mapping (pipeline.relocalisation).
template <class Io>
void visit(Io& io, MotionLimits& c) {
  io.field("max_speed", c.max_speed, non_negative);
  io.field("max_turn_rate_deg", c.max_turn_rate_deg, non_negative);
  io.field("jump_translation", c.jump_translation, non_negative);
  io.field("jump_rotation_deg", c.jump_rotation_deg, non_negative);
}

template <class Io>
void visit(Io& io, RelocalisationConfig& c) {
  io.field("enabled", c.enabled);
  io.field("every_frames", c.every_frames, at_least(1));
  io.field("min_inliers", c.min_inliers, at_least(3));
  io.field("verify_candidates", c.verify_candidates, at_least(1));
  visit(io, c.motion);
}

template <class Io>
void visit(Io& io, VerificationConfig& c) {
  io.field("min_inlier_fraction", c.min_inlier_fraction, in_range(above(0.0), 1.0));
  io.field("agree_translation", c.agree_translation, positive);
  io.field("agree_rotation_deg", c.agree_rotation_deg, positive);
  io.field("second_look", c.second_look);
  io.field("unlinked_factor", c.unlinked_factor, in_range(above(0.0), 1.0));
  io.field("agree_distance", c.agree_distance, positive);
  io.field("min_agreement", c.min_agreement, fraction);
  io.field("free_space_margin", c.free_space_margin, positive);
  io.field("free_space_margin_per_m2", c.free_space_margin_per_m2, non_negative);
  io.field("max_free_space_violation", c.max_free_space_violation, fraction);
  io.field("max_volume_violation", c.max_volume_violation, fraction);
  io.field("max_sigma_translation", c.max_sigma_translation, positive);
  io.field("max_sigma_rotation_deg", c.max_sigma_rotation_deg, positive);
}

/// Switches that were measured and left off (or on); their records say what each did.
template <class Io>
void visit_experimental(Io& io, PipelineConfig& c) {
  io.comment(
      "EXPERIMENTAL: A/B switches measured and left at these values (docs/records/); not for production");
  odometry::visit_experimental(io, c.tracker);  // photometric_affine, robust_term_scales, residual_scale
  map::visit_experimental(io, c.tsdf);          // depth_weight_*: docs/records/defaults.md
  io.field("recovery_use_features", c.recovery.use_features);  // docs/records/relocalisation.md
  io.section("wide_search", [&](auto& s) { odometry::visit(s, c.wide_search); });
  io.section("inject_loops", [&](auto& s) { visit(s, c.loops.inject); });  // scripts/hard_cases.sh
}

template <class Io>
void visit(Io& io, PipelineConfig& c) {
  io.field("model_downscale", c.model_downscale);
  io.check(c.model_downscale == 1 || c.model_downscale == 2 || c.model_downscale == 4, "model_downscale",
           text("must be 1, 2 or 4 (got ", c.model_downscale, ")"));
  io.section("model_refresh", [&](auto& s) { visit(s, c.model_refresh); });
  io.section("submaps", [&](auto& s) { visit(s, c.submaps); });
  io.section("tsdf", [&](auto& s) { map::visit(s, c.tsdf); });
  io.section("tracker", [&](auto& s) { odometry::visit(s, c.tracker); });
  io.field("use_backend", c.use_backend);
  io.field("synchronous_backend", c.synchronous_backend);
  io.field("localise_only", c.localise_only);
  io.section("map_memory", [&](auto& s) { visit(s, c.map_memory); });
  // Checked also without the back-end: a bad value is an error where it is written.
  io.section("backend", [&](auto& s) { backend::visit(s, c.backend); });
  io.section("loops", [&](auto& s) { visit(s, c.loops); });
  io.section("recovery", [&](auto& s) { visit(s, c.recovery); });
  io.section("place_recognition", [&](auto& s) { visit(s, c.place_recognition); });
  io.section("relocalisation", [&](auto& s) { visit(s, c.relocalisation); });
  io.section("verification", [&](auto& s) { visit(s, c.verification); });
  io.section("experimental", [&](auto& s) { visit_experimental(s, c); });
}

}  // namespace fdslam::pipeline
