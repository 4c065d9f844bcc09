#pragma once
// Loop detection with the learned descriptors (place/descriptor_model.hpp): when a sub-map closes, its
// coloured zero-level cloud is described (M keypoints with local descriptors, one global descriptor); its k
// nearest older sub-maps in global-descriptor space, among all of them (not only those near the pose
// guess), are candidates; each is aligned by RANSAC absolute orientation on mutual local-descriptor
// matches and verified densely (the keyframe tracked against the candidate's ray-cast from the RANSAC
// pose, with the overlap test of the dense loop constraints). Every candidate is logged with why it was
// accepted or not.
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "fdslam/backend/bundle_adjustment.hpp"
#include "fdslam/core/camera.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/odometry/pyramid.hpp"
#include "fdslam/pipeline/loop_candidate.hpp"
#include "fdslam/pipeline/submap.hpp"
#include "fdslam/pipeline/verification.hpp"
#include "fdslam/place/descriptor_model.hpp"
#include "fdslam/place/global_index.hpp"
#include "fdslam/place/point_cloud.hpp"
#include "fdslam/registration/keypoints.hpp"

namespace fdslam::pipeline {

struct PlaceRecognitionConfig {
  bool enabled = true;
  std::string model;               ///< descriptor model file; empty: the shipped one
  place::CloudConfig cloud;        ///< the sub-map cloud (budget N)
  int candidates = 3;              ///< k nearest older sub-maps in global-descriptor space
  int skip_recent = 1;             ///< sub-maps k-1 .. k-skip_recent are no candidates (odometry links them)
  std::size_t min_inliers = 12;    ///< RANSAC inliers among the mutual local-descriptor matches
  double inlier_threshold = 0.05;  ///< m, RANSAC

  /// Throws InputError naming the field for values that cannot work.
  void validate() const;
};

/// Per sub-map times of the learned path (ms, on the back-end's thread).
struct PlaceTiming {
  int submap = 0;
  double describe_ms = 0.0, retrieval_ms = 0.0, alignment_ms = 0.0;
};

/// What verification sees of the sub-maps (borrowed for one call; the volumes are closed: const ray-casts).
struct SubmapViews {
  const VolumeHandles& volumes;            ///< by sub-map id, the query's included
  const odometry::FramePyramid& keyframe;  ///< the query sub-map's keyframe
  /// Sub-map j's keyframe pyramid (empty: no verification the other way).
  std::function<odometry::FramePyramid(int)> older_keyframe;
  const AlignmentVerifier& verifier;  ///< the keyframes' pyramids are at its model camera's resolution
  std::vector<int> linked = {};       ///< candidates already constrained to the query: logged, not aligned
};

/// The sub-maps' descriptors. Thread-safe: add_submap() runs on the back-end's worker (one call at a time),
/// relocalise_submap() on another thread, timings() anywhere; the model runs one cloud at a time.
class PlaceDatabase {
 public:
  /// Loads the model (InputError naming the file when it cannot be read).
  explicit PlaceDatabase(const PlaceRecognitionConfig& config);

  /// Describes closed sub-map k (views.volumes[k], in its keyframe frame), finds and verifies its loop
  /// candidates among the sub-maps described before, then stores it. Every candidate goes to `log`.
  /// Returns the accepted constraints {candidate, k, T_candidate_k}.
  /// `veto`: why an accepted candidate is refused after all (e.g. it disagrees with the odometry), or
  /// empty; null: none.
  using Veto = std::function<std::string(const LoopCandidate&)>;
  std::vector<backend::RelativePoseConstraint> add_submap(int k, const SubmapViews& views,
                                                          double sigma_translation, double sigma_rotation,
                                                          LoopLog& log, const Veto& veto = {});
  /// An unanchored closed sub-map k (not stored): its candidates among the stored sub-maps j with
  /// anchored[j], found and verified as add_submap does (accepted ones have T_candidate_submap).
  std::vector<LoopCandidate> relocalise_submap(int k, const SubmapViews& views,
                                               const std::vector<bool>& anchored) const;

  std::vector<PlaceTiming> timings() const;

 private:
  std::optional<place::CloudDescriptors> describe(const map::TsdfVolume& volume) const;
  std::vector<LoopCandidate> match(int k, const place::CloudDescriptors& query,
                                   const std::function<bool(int)>& is_candidate, const SubmapViews& views,
                                   PlaceTiming& timing) const;
  void verify(LoopCandidate& c, const Pose& T_ransac, const SubmapViews& views) const;

  PlaceRecognitionConfig config_;
  place::DescriptorModel model_;
  mutable std::mutex model_mutex_;  // one describe() at a time
  mutable std::mutex data_mutex_;   // guards index_, keypoints_, timings_
  place::GlobalIndex index_;
  std::vector<registration::Keypoints3d>
      keypoints_;  ///< local descriptors by sub-map id (none for one too small)
  std::vector<PlaceTiming> timings_;
};

}  // namespace fdslam::pipeline
