#pragma once
// The registration's fields, with their bounds (core/config_fields.hpp): place.ransac and place.match in the
// YAML.
#include "fdslam/core/config_fields.hpp"
#include "fdslam/registration/keypoints.hpp"
#include "fdslam/registration/ransac.hpp"

namespace fdslam::registration {

template <class Io>
void visit(Io& io, RansacConfig& c) {
  io.field("inlier_threshold", c.inlier_threshold, positive);  // m
  io.field("max_iterations", c.max_iterations, at_least(1));
  io.field("confidence", c.confidence, in_range(above(0.0), below(1.0)));
  io.field("edge_length_ratio", c.edge_length_ratio, in_range(0.0, below(1.0)));
  io.field("min_sample_spread", c.min_sample_spread, non_negative);  // m
  io.field("min_inliers", c.min_inliers, at_least(3));               // a rigid motion needs three points
  io.field("seed", c.seed);
}

template <class Io>
void visit(Io& io, MatchConfig& c) {
  io.field("max_hamming", c.max_hamming);
  io.field("against_every_point", c.against_every_point);
}

}  // namespace fdslam::registration
