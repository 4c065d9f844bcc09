#pragma once
// The back-end's fields, with their bounds (core/config_fields.hpp): pipeline.backend in the YAML.
#include "fdslam/backend/bundle_adjustment.hpp"
#include "fdslam/backend/sparse_backend.hpp"
#include "fdslam/core/config_fields.hpp"
#include "fdslam/features/feature_fields.hpp"

namespace fdslam::backend {

template <class Io>
void visit(Io& io, BaConfig& c) {
  io.field("max_iterations", c.max_iterations, at_least(1));
  io.field("refine_iterations", c.refine_iterations, non_negative);
  io.field("depth_sigma_factor", c.depth_sigma_factor, positive);
  io.field("huber_mono", c.huber_mono, positive);
  io.field("huber_rgbd", c.huber_rgbd, positive);
  io.field("chi2_outlier_mono", c.chi2_outlier_mono, positive);
  io.field("chi2_outlier_rgbd", c.chi2_outlier_rgbd, positive);
  io.field("dense_schur_max_keyframes", c.dense_schur_max_keyframes, non_negative);
  io.field("num_threads", c.num_threads, at_least(1));
}

template <class Io>
void visit(Io& io, SparseBackendConfig& c) {
  io.field("local_window", c.local_window, at_least(1));
  io.field("final_global_ba", c.final_global_ba);
  io.field("odometry_sigma_translation", c.odometry_sigma_translation, positive);
  io.field("odometry_sigma_rotation", c.odometry_sigma_rotation, positive);
  io.field("feature_sigma_scale", c.feature_sigma_scale, positive);
  io.section("orb", [&](auto& s) { visit(s, c.orb); });
  visit(io, c.map);  // its sections: association, culling, refinement (depth_sigma_factor: ba's), loop_fusion
  io.section("ba", [&](auto& s) { visit(s, c.ba); });
}

}  // namespace fdslam::backend
