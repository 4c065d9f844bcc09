#pragma once
// The relocaliser: puts an unanchored segment (Atlas) back into the map, two ways.
//
//  - Frame level, while tracking: every few frames of an unanchored segment, the current frame's ORB is
//    matched against the keyframes of the anchored sub-maps (and the last frame tracked before the loss),
//    and the best RANSAC poses are checked by verify_alignment (relocalise_frame).
//  - Sub-map level, in the background: when a sub-map of the unanchored segment closes, its learned
//    descriptors are matched against the anchored sub-maps' (PlaceDatabase::relocalise_submap) on a task
//    of its own while tracking goes on (one task at a time; the newest sub-map that closes meanwhile goes
//    next).
//
// Either returns a SegmentAnchor; System applies it (Atlas::anchor_segment, the back-end's constraint).
//
// Thread-safety: its methods run on the caller of System::process. The background task reads only what it
// was given when it started: the closed sub-maps' volume handles and keyframes, the place database
// (thread-safe) and the verifier (immutable). It is waited for by collect(wait = true) and by the
// destructor.
#include <cstddef>
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/pipeline/atlas.hpp"
#include "fdslam/pipeline/config.hpp"
#include "fdslam/pipeline/frontend.hpp"
#include "fdslam/pipeline/place_recognition.hpp"
#include "fdslam/pipeline/relocalisation.hpp"
#include "fdslam/pipeline/verification.hpp"

namespace fdslam::pipeline {

/// A relocalisation to apply: the active unanchored segment moves so that the view at T_active_camera in
/// the active sub-map sits at relocalisation.T_submap_camera in the target sub-map.
struct SegmentAnchor {
  Relocalisation relocalisation;
  Pose T_active_camera = Pose::Identity();
  std::size_t frame_index = 0;  ///< data-set index of the relocalised frame (or keyframe)
  RelocalisationEvent::By by = RelocalisationEvent::By::Frame;
};

class Relocaliser {
 public:
  /// `camera`: the input frames'. `places`: the learned descriptors (null: no sub-map relocalisation).
  Relocaliser(const PipelineConfig& config, const PinholeCamera& camera,
              std::shared_ptr<const AlignmentVerifier> verifier, std::shared_ptr<PlaceDatabase> places);
  ~Relocaliser();  // waits for the background task

  /// The current frame (its ORB from the front-end, computed once, and its pyramid) relocalised against
  /// the keyframes of the anchored sub-maps among the first `end`, or nullopt.
  std::optional<Relocalisation> relocalise(const RgbdFrame& frame, Frontend& frontend, const Atlas& atlas,
                                           std::size_t end);

  /// A loss started an unanchored segment; `before_loss`: the last frame tracked into an anchored
  /// sub-map before it, a further view to relocalise against.
  void segment_lost(std::optional<Frontend::TrackedView> before_loss);
  /// Called for each tracked frame of an unanchored segment: relocalises it when it is one of the first
  /// RelocalisationConfig::every_frames frames, or every every_frames-th after them.
  std::optional<SegmentAnchor> track_unanchored(const RgbdFrame& frame, Frontend& frontend,
                                                const Atlas& atlas);

  /// Closed sub-map `submap` of the unanchored segment: starts its descriptor relocalisation (or queues it
  /// behind the running one).
  void submap_closed(const Atlas& atlas, std::size_t submap);
  /// The descriptor relocalisation's best accepted candidate, once its task is done (`wait`, or
  /// PipelineConfig::synchronous_backend: blocks for it), when the segment is still unanchored; otherwise
  /// the queued sub-map's task starts.
  std::optional<SegmentAnchor> collect(const Atlas& atlas, bool wait);
  /// A descriptor relocalisation runs (collect(wait = true) until false to drain it).
  bool busy() const { return task_.valid(); }

  /// Every candidate of the descriptor relocalisations (submap: the unanchored one; candidate: an
  /// anchored one), accepted or not.
  const std::vector<LoopCandidate>& candidates() const { return candidates_; }

 private:
  /// Relocalisation targets: the keyframes of the anchored sub-maps among the first `end`.
  std::vector<RelocalisationTarget> keyframe_targets(const Atlas& atlas, std::size_t end);
  const registration::Keypoints3d& keyframe_orb(const Atlas& atlas, std::size_t submap);
  std::optional<Relocalisation> relocalise(const RgbdFrame& frame, Frontend& frontend,
                                           const std::vector<RelocalisationTarget>& targets) const;
  void start_task(const Atlas& atlas, std::size_t submap);

  PipelineConfig config_;
  PinholeCamera camera_;
  std::shared_ptr<const AlignmentVerifier> verifier_;
  std::shared_ptr<PlaceDatabase> places_;

  std::vector<std::optional<registration::Keypoints3d>>
      keyframe_orb_;                                  ///< per sub-map, computed when first needed
  std::optional<Frontend::TrackedView> before_loss_;  ///< the last frame tracked before the segment's loss
  int frames_unanchored_ = 0;                         ///< tracked frames of the segment so far

  /// The running descriptor relocalisation of closed sub-map task_submap_.
  std::future<std::vector<LoopCandidate>> task_;
  std::size_t task_submap_ = 0;
  std::optional<std::size_t> next_;  ///< closed while the task ran: described next
  std::vector<LoopCandidate> candidates_;
};

}  // namespace fdslam::pipeline
