#pragma once
// The learned descriptors' fields, with their bounds (core/config_fields.hpp): train.net and the clouds'
// budgets (pipeline.place_recognition.max_points, fragments.cloud) in the YAML.
#include "fdslam/core/config_fields.hpp"
#include "fdslam/place/descriptor_model.hpp"
#include "fdslam/place/point_cloud.hpp"

namespace fdslam::place {

template <class Io>
void visit(Io& io, CloudConfig& c) {
  io.field("max_points", c.max_points, at_least(1));
  io.field("min_points", c.min_points);
  io.check(c.min_points <= c.max_points, "min_points",
           text("(", c.min_points, ") exceeds max_points (", c.max_points, ")"));
  io.field("min_leaf", c.min_leaf, positive);  // m
}

/// The network's shape: every layer has at least one channel, neighbour and keypoint.
template <class Io>
void visit(Io& io, NetConfig& c) {
  io.field("k_local", c.k_local, at_least(1));
  io.field("local_dim", c.local_dim, at_least(1));
  io.field("keypoints", c.keypoints, at_least(1));
  io.field("nms_radius", c.nms_radius, non_negative);  // m
  io.field("k_global", c.k_global, at_least(1));
  io.field("global_hidden", c.global_hidden, at_least(1));
  io.field("vlad_dim", c.vlad_dim, at_least(1));
  io.field("clusters", c.clusters, at_least(1));
  io.field("global_dim", c.global_dim, at_least(1));
  io.field("offset_scale", c.offset_scale, positive);  // m
  io.field("neighbourhood_local", c.neighbourhood_local);
  io.field("global_on_keypoints", c.global_on_keypoints);
}

}  // namespace fdslam::place
