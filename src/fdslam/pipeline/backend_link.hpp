#pragma once
// The link to the sparse back-end (backend::SparseBackend, its own worker thread): what crosses to it and
// what comes back.
//
// Out: each closed sub-map of an anchored segment as a keyframe job, in order (its keyframe's colour, a
// callable that ray-casts its points, the loop closer's search, and a relocalisation's constraint when
// the sub-map's segment was anchored by one). A sub-map of an unanchored segment waits until the segment
// is anchored or given up: the back-end would otherwise carry the guessed pose into bundle adjustment.
// Back: the optimised sub-map poses, published by the worker and applied to the atlas on the caller's
// thread.
//
// Thread-safety: called by the caller of System::process only; the back-end's worker reads what the jobs
// hold (closed sub-maps' volume handles and keyframes), never the atlas. Without a back-end
// (PipelineConfig::use_backend false) every call does nothing.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fdslam/backend/sparse_backend.hpp"
#include "fdslam/core/camera.hpp"
#include "fdslam/pipeline/atlas.hpp"
#include "fdslam/pipeline/config.hpp"
#include "fdslam/pipeline/loop_closer.hpp"

namespace fdslam::pipeline {

class BackendLink {
 public:
  /// Starts the back-end's worker when config.use_backend. `camera`: the keyframes' camera.
  BackendLink(const PipelineConfig& config, const PinholeCamera& camera);
  ~BackendLink();  // stops the worker

  bool enabled() const { return backend_ != nullptr; }

  /// Submits the closed sub-maps up to `last` in order; an unanchored one (and those after it) waits until
  /// it is anchored, unless `force` (its segment was given up, or the sequence ended). Synchronous
  /// (PipelineConfig::synchronous_backend): returns once the worker has done them.
  void submit_closed(const Atlas& atlas, std::size_t last, const LoopCloser& loops, bool force = false);
  /// The relocalisation that anchored the active sub-map's segment (from = the target, to = the active
  /// sub-map), for that sub-map's job.
  void set_relocalisation(const backend::RelativePoseConstraint& constraint) { pending_reloc_ = constraint; }
  /// The active segment was given up: its relocalisation constraint is dropped.
  void drop_relocalisation() { pending_reloc_.reset(); }
  /// Applies the back-end's newest published poses to the atlas (Atlas::apply_optimised_poses), if any.
  void apply_poses(Atlas& atlas);
  /// End of the run: with `complete`, the last sub-map's job and the final global bundle adjustment;
  /// then waits for the worker's queue and applies its poses.
  void finish(Atlas& atlas, const LoopCloser& loops, bool complete);

  std::vector<backend::KeyframeReport> reports() const;
  std::vector<std::string> errors() const;

 private:
  PinholeCamera camera_;
  bool final_global_ba_ = true;
  bool synchronous_ = false;  ///< PipelineConfig::synchronous_backend
  std::size_t submitted_ = 0;  ///< sub-maps [0, submitted_) are submitted
  std::uint64_t version_ = 0;  ///< of the poses last applied
  std::optional<backend::RelativePoseConstraint> pending_reloc_;
  std::unique_ptr<backend::SparseBackend> backend_;
};

}  // namespace fdslam::pipeline
