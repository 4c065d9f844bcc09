#pragma once
// The training's fields, with their bounds (core/config_fields.hpp): train.* in the YAML.
#include "fdslam/core/config_fields.hpp"
#include "fdslam/place/place_fields.hpp"
#include "fdslam/training/training.hpp"

namespace fdslam::place {

inline constexpr double kMinLearningRate = 1e-12;  ///< a smaller one would not move the weights

template <class Io>
void visit(Io& io, LocalStageConfig& c) {
  io.field("epochs", c.epochs, non_negative);
  io.field("pairs_per_batch", c.pairs_per_batch, at_least(1));
  io.field("steps_per_epoch", c.steps_per_epoch, non_negative);
  io.field("anchors", c.anchors, at_least(2));
  io.field("min_overlap", c.min_overlap, non_negative);
  io.field("max_overlap", c.max_overlap);
  io.check(c.min_overlap <= c.max_overlap, "min_overlap",
           text("must not exceed max_overlap (got ", c.min_overlap, " > ", c.max_overlap, ")"));
  io.field("positive_radius", c.positive_radius, at_least(1e-6));  // m
  io.field("negative_radius", c.negative_radius);
  io.check(c.negative_radius > c.positive_radius, "negative_radius",
           text("must exceed positive_radius (got ", c.negative_radius, ")"));
  io.field("margin", c.margin);
  io.field("negative_weight", c.negative_weight);
  io.field("saliency_weight", c.saliency_weight);
  io.field("learning_rate", c.learning_rate, at_least(kMinLearningRate));
}

template <class Io>
void visit(Io& io, GlobalStageConfig& c) {
  io.field("epochs", c.epochs, non_negative);
  io.field("steps_per_epoch", c.steps_per_epoch, non_negative);
  io.field("positives", c.positives, at_least(1));
  io.field("negatives", c.negatives, at_least(1));
  io.field("same_sequence_negatives", c.same_sequence_negatives, non_negative);
  io.field("positive_overlap", c.positive_overlap);
  io.field("negative_overlap", c.negative_overlap);
  io.check(
      c.negative_overlap <= c.positive_overlap, "negative_overlap",
      text("must not exceed positive_overlap (got ", c.negative_overlap, " > ", c.positive_overlap, ")"));
  io.field("margin1", c.margin1);
  io.field("margin2", c.margin2);
  io.field("learning_rate", c.learning_rate, at_least(kMinLearningRate));
}

template <class Io>
void visit(Io& io, AugmentConfig& c) {
  io.field("yaw", c.yaw);
  io.field("tilt_sigma", c.tilt_sigma);
  io.field("tilt_clip", c.tilt_clip);
  io.field("jitter_sigma", c.jitter_sigma);
  io.field("jitter_clip", c.jitter_clip);
  io.field("colour_sigma", c.colour_sigma);
}

template <class Io>
void visit(Io& io, TrainConfig& c) {
  io.section("net", [&](auto& s) { visit(s, c.net); });
  io.section("local", [&](auto& s) { visit(s, c.local); });
  io.section("global", [&](auto& s) { visit(s, c.global); });
  io.section("augment", [&](auto& s) { visit(s, c.augment); });
  io.field("weight_decay", c.weight_decay, non_negative);
  io.field("seed", c.seed);
}

}  // namespace fdslam::place
