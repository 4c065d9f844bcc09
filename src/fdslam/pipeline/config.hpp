#pragma once
// The pipeline's configuration: one field per setting of each stage (pipeline.* in the YAML).
#include "fdslam/backend/sparse_backend.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/odometry/tracker.hpp"
#include "fdslam/pipeline/feature_guess.hpp"
#include "fdslam/pipeline/loop_alignment.hpp"
#include "fdslam/pipeline/map_memory.hpp"
#include "fdslam/pipeline/place_recognition.hpp"
#include "fdslam/pipeline/relocalisation.hpp"
#include "fdslam/pipeline/verification.hpp"

namespace fdslam::pipeline {

struct SubmapConfig {
  double max_translation = 1.0;    ///< m from the keyframe before a new sub-map starts
  double max_rotation_deg = 60.0;  ///< degrees from the keyframe before a new sub-map starts
  /// Hand-over: for this many frames after a sub-map starts (from a keyframe, not after a loss), tracking
  /// still uses the previous sub-map's model, while the frames already go into the new one. A fresh sub-map's
  /// model is a single frame; tracking against it at once costs accuracy at every switch
  /// (docs/records/defaults.md).
  int handover_frames = 20;
  /// During the hand-over the previous sub-map's model is used only while it covers at least this fraction
  /// of the frame's valid depth pixels; otherwise (the camera has turned away from it, as in fast rotations)
  /// the new sub-map's own model is ray-cast instead.
  double handover_min_coverage = 0.7;
};

/// When the model is ray-cast again. After each frame's integration the model is ray-cast at the frame's
/// pose, unless the one already rendered is recent: it has served fewer than max_frames frames, is of the
/// same sub-map, was rendered within max_translation and max_rotation_deg of the camera, and no check has
/// ray-cast another pose into the buffer since. The next frame is then tracked against that model, which
/// lacks the newest frames' fusion. 1 = after every frame, as KinectFusion does. The defaults save about
/// two ray-casts in three on a slow camera at no cost in ATE (docs/records/rendering.md).
struct ModelRefreshConfig {
  int max_frames = 3;             ///< frames one ray-cast may serve (1: ray-cast after every frame)
  double max_translation = 0.05;  ///< m between the model's pose and the camera, at most
  double max_rotation_deg = 3.0;  ///< degrees between the model's pose and the camera, at most
};

struct PipelineConfig {
  map::TsdfConfig tsdf;
  odometry::TrackerConfig tracker;
  SubmapConfig submaps;
  /// Sparse feature map + bundle adjustment over sub-map poses in a background thread.
  bool use_backend = true;
  /// The caller waits for the back-end after each keyframe it submits, and for each descriptor
  /// relocalisation it starts, instead of picking their results up when they are ready: a run with the
  /// back-end is then repeatable, for comparing two builds or settings (slower; off in production).
  bool synchronous_backend = false;
  backend::SparseBackendConfig backend;
  /// Dense loop constraints from each closed keyframe to the older sub-maps near it (with the back-end).
  LoopAlignmentConfig loops;
  /// Loops found by the learned descriptors among all older sub-maps (with the back-end).
  PlaceRecognitionConfig place_recognition;
  /// A frame the dense tracker loses is retried from an ORB + RANSAC pose against the previous frame.
  FeatureGuessConfig recovery;
  /// A checked frame (FeatureGuessConfig) that the features do not confirm is also tracked after a wider
  /// search of the coarsest pyramid level around the motion guess.
  odometry::WideSearchConfig wide_search;
  /// A sub-map started after a loss is unanchored until a frame in it is relocalised against an older one.
  RelocalisationConfig relocalisation;
  /// The thresholds of every check of a loop or relocalisation (verify_alignment).
  VerificationConfig verification;
  /// The model is ray-cast and tracked at the input size divided by this (1, 2 or 4). 2 (320x240 for
  /// 640x480 input) keeps tracking accurate to well under a voxel and costs a quarter of the ray-cast.
  int model_downscale = 2;
  ModelRefreshConfig model_refresh;
  /// Track in a loaded map (System::adopt_map) without changing it: no integration, no new sub-maps, no
  /// back-end. Each frame is tracked against the ray-cast of one loaded sub-map; a frame that tracking
  /// loses (and the first) is relocalised against the map's keyframes, and has no pose when that fails.
  bool localise_only = false;
  /// Closed sub-maps kept compact while unread, and spilled to disk past a memory budget.
  MapMemoryConfig map_memory;

  /// Throws InputError for values that cannot work.
  void validate() const;
};

}  // namespace fdslam::pipeline
