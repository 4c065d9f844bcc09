#pragma once
// The localiser (--localise-only): the front-end's tracking against a loaded map that nothing changes.
//
// Each frame is tracked against the model from the motion guess, the model being a ray-cast of one loaded
// sub-map; a frame that tracking loses (and the first) is relocalised against the map's keyframes
// (Relocaliser), and has no pose when that fails. No frame is integrated, no sub-map starts, and the
// back-end does not run. After each frame with a pose the model is ray-cast there, from the sub-map it
// was in while that one covers the frame, else from the sub-map whose keyframe is nearest.
//
// Thread-safety: not thread-safe; the caller of System::process uses it, with the other stages it is
// handed.
#include <cstddef>

#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/pipeline/atlas.hpp"
#include "fdslam/pipeline/config.hpp"
#include "fdslam/pipeline/frame_record.hpp"
#include "fdslam/pipeline/frontend.hpp"
#include "fdslam/pipeline/relocaliser.hpp"

namespace fdslam::pipeline {

class Localiser {
 public:
  /// `submaps`: the sub-map thresholds that measure which keyframe is nearest.
  explicit Localiser(const SubmapConfig& submaps) : submaps_(submaps) {}

  /// Localises the frame (its pyramid built by frontend.begin_frame) in the atlas's loaded sub-maps and
  /// fills `record`: its sub-map and pose there, or submap -1 and lost when it has no pose.
  void process(const RgbdFrame& frame, FrameRecord& record, Frontend& frontend, Atlas& atlas,
               Relocaliser& relocaliser) const;

 private:
  /// Ray-casts the model at T_world_camera from the sub-map `current` while it covers the frame
  /// (SubmapConfig::handover_min_coverage), else from the one whose keyframe is nearest.
  void raycast_model(Frontend& frontend, const Atlas& atlas, std::size_t current, const Pose& T_world_camera,
                     const cv::Mat& depth) const;

  SubmapConfig submaps_;
};

}  // namespace fdslam::pipeline
