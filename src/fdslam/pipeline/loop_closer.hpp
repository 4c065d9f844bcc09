#pragma once
// The loop closer: for each closed sub-map, the loops to older ones, as constraints for bundle adjustment.
//
// Two searches, each alignment checked by verify_alignment:
//  - near the pose guess: the keyframe aligned densely to the older sub-maps whose keyframes lie near it at
//    the back-end's current poses (align_to_older_submaps, LoopAlignmentConfig);
//  - anywhere: the sub-map's learned descriptors matched against all older sub-maps' (PlaceDatabase).
// Every candidate, accepted or not, goes to the loop log (stats.json `loops`).
//
// Thread-safety: search() returns the work for closed sub-map k as a callable that the back-end's worker
// runs when it reaches k's keyframe, with its poses at that moment; the callable holds what it reads (the
// closed sub-maps' volume handles, keyframes, the verifier and the place database, all safe to read from
// there). candidates() and timings() may be called from any thread.
#include <cstddef>
#include <memory>
#include <vector>

#include "fdslam/backend/sparse_backend.hpp"
#include "fdslam/core/camera.hpp"
#include "fdslam/pipeline/atlas.hpp"
#include "fdslam/pipeline/config.hpp"
#include "fdslam/pipeline/place_recognition.hpp"
#include "fdslam/pipeline/verification.hpp"

namespace fdslam::pipeline {

class LoopCloser {
 public:
  /// `camera`: the keyframes' camera. `places`: the learned descriptors (null: the dense search only).
  /// `motion`: how far the camera can have moved while lost (a loop across a loss is bounded by it).
  LoopCloser(const LoopAlignmentConfig& config, const PinholeCamera& camera,
             std::shared_ptr<const AlignmentVerifier> verifier, std::shared_ptr<PlaceDatabase> places,
             const MotionLimits& motion = {});

  /// The loop search of closed sub-map `index` (sub-maps 0..index are closed: nothing integrates into them
  /// any more), for the back-end's KeyframeJob::loop_constraints; empty when there is nothing to search.
  using Search = std::function<std::vector<backend::RelativePoseConstraint>(const std::vector<Pose>&)>;
  Search search(const Atlas& atlas, std::size_t index) const;

  /// Every loop candidate so far (dense near the pose guess, and learned).
  std::vector<LoopCandidate> candidates() const { return log_->entries(); }
  /// The learned path's per-sub-map times.
  std::vector<PlaceTiming> timings() const;

 private:
  LoopAlignmentConfig config_;
  MotionLimits motion_;
  PinholeCamera camera_;
  std::shared_ptr<const AlignmentVerifier> verifier_;
  std::shared_ptr<PlaceDatabase> places_;
  std::shared_ptr<LoopLog> log_ = std::make_shared<LoopLog>();
};

}  // namespace fdslam::pipeline
