#pragma once
// The sparse feature map: keyframes (one per sub-map) with ORB features, and map points with their
// observations. New keyframes are associated projectively with the points of nearby keyframes (after Hsiao
// et al., "Keyframe-based dense planar SLAM", ICRA 2017, as FD-SLAM does): project each point, search
// keypoints within a radius, accept if the keypoint has depth, the 3-D points agree and the descriptors are
// close. The keyframe pose is then refined on the matches (refine_pose), outliers pruned, and only then are
// observations committed and unmatched features with depth made into new points.
//
// Not thread-safe: one thread (the back-end's) owns a FeatureMap.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/features/orb_features.hpp"
#include "fdslam/features/pose_refinement.hpp"

namespace fdslam::features {

class KeypointGrid;

/// One projective search: radius around each projection and descriptor tests.
struct SearchPass {
  double radius_px = 15.0;
  int max_hamming = 50;
  double max_ratio = 0.8;  ///< best / second-best Hamming distance among the candidates
};

/// Association runs twice, as ORB-SLAM tracks (a wide search from the motion guess, then the local map
/// from the refined pose): a coarse pass from the odometry guess with strict descriptor tests, a pose
/// refinement, and a fine pass from the refined pose (from the guess when the coarse pass failed) with a
/// small radius and looser descriptor tests. On the synthetic association test one wide, loose pass
/// (15 px, Hamming 100, ratio 0.9) gives precision 0.80 / recall 0.41, the two passes 0.89 / 0.46.
struct AssociationConfig {
  SearchPass coarse{15.0, 50, 0.8};  ///< 15 px covers ~4 cm of odometry error at 2 m
  /// ORB-SLAM's TH_HIGH: the radius and 3-D tests already reject most wrong candidates, and true matches
  /// across a 30 cm / 16 deg baseline have widely spread descriptor distances (synthetic scene: 40 % > 50).
  SearchPass fine{4.0, 100, 0.9};
  double max_point_distance = 0.08;       ///< m between a map point and the keypoint's 3-D point (world)
  int max_neighbours = 8;                 ///< keyframes whose points are projected
  double neighbour_radius = 4.0;          ///< m between keyframe centres
  double neighbour_max_angle_deg = 90.0;  ///< between viewing directions
};

struct CullingConfig {
  int min_visible = 4;            ///< judge a point only after it was in view of this many keyframes
  double min_found_ratio = 0.25;  ///< matched / in view; below: culled (ORB-SLAM's found ratio)
};

/// fuse_loop's search. The loop's pose is a dense alignment (~1 cm), so the 3-D test is tighter than the
/// association's; the descriptor tests are the fine pass's (stricter ones lose true pairs, not wrong ones;
/// measured in docs/records/relocalisation.md).
struct LoopFusionConfig {
  SearchPass search{4.0, 100, 0.9};
  double max_point_distance = 0.03;  ///< m, in the other keyframe's frame
  int neighbours = 3;  ///< each side is the loop's keyframe and this many of its neighbours (neighbours())
};

struct FeatureMapConfig {
  AssociationConfig association;
  LoopFusionConfig loop_fusion;
  RefinementConfig refinement;
  CullingConfig culling;

  /// Throws InputError naming `what` (its prefix, e.g. "backend") and the field for values that cannot
  /// work.
  void validate(const std::string& what) const;
};

struct Observation {
  int keyframe = 0;
  int keypoint = 0;
};

struct MapPoint {
  Vec3 p_world = Vec3::Zero();
  cv::Mat descriptor;  ///< representative: the observation's descriptor closest to all others (median)
  std::vector<Observation> observations;
  int visible = 0;  ///< keyframes in whose image it projected
  int found = 0;    ///< keyframes that matched it
  bool culled = false;
};

struct FeatureKeyframe {
  Pose T_world_keyframe = Pose::Identity();
  KeyframeFeatures features;
  std::vector<int> point_of_keypoint;  ///< map point index per keypoint, -1 = none
};

/// What one add_keyframe did.
struct KeyframeStats {
  int keypoints = 0, with_depth = 0;
  int candidates = 0;  ///< map points of the neighbours projecting into the image
  int matches = 0;     ///< accepted by the association tests
  int inliers = 0;     ///< of the matches, after pose refinement
  int new_points = 0, culled_points = 0;
  bool refined = false;
  Pose T_world_keyframe_refined = Pose::Identity();  ///< the refinement's pose (the guess when !refined)
  double inlier_ratio() const { return matches ? double(inliers) / matches : 0.0; }
};

/// What one fuse_loop did.
struct LoopFusionStats {
  int matched = 0;  ///< points of one keyframe found at a keypoint of the other
  int merged = 0;   ///< of those, two points made one
  int added = 0;    ///< of those, a keypoint without a point joined the point's observations
};

class FeatureMap {
 public:
  explicit FeatureMap(const PinholeCamera& camera, const FeatureMapConfig& config = {});

  /// Adds a keyframe at T_world_keyframe (the dense odometry's pose, kept as the keyframe's pose) with its
  /// features; the new keyframe's index is keyframes().size() - 1. Throws InputError for a non-finite pose
  /// or features whose arrays disagree in size.
  KeyframeStats add_keyframe(const Pose& T_world_keyframe, KeyframeFeatures features);

  /// Keyframes near `T_world_camera` (centre distance, viewing angle), nearest first, at most max_neighbours,
  /// excluding index `exclude`; the most recent keyframe is always included.
  std::vector<int> neighbours(const Pose& T_world_camera, int exclude = -1) const;

  /// A loop or relocalisation between keyframes a and b at T_a_b (their poses may still disagree with it:
  /// the drift the loop closes). Each side is the keyframe and its nearest neighbours; the points each side
  /// sees are projected into the other side's keyframes through T_a_b and searched for with the
  /// LoopFusionConfig tests in that keyframe's frame. A match to a keypoint with its own point merges the
  /// two points (the one with more observations stays, keeping its position) unless one keyframe sees both;
  /// one to a keypoint without a point adds the observation.
  /// After it the sparse map ties the two sub-maps, as ORB-SLAM fuses map points on a loop. Throws
  /// InputError for an unknown keyframe or a non-finite pose.
  LoopFusionStats fuse_loop(int a, int b, const Pose& T_a_b);

  /// After optimisation: new poses / positions. Removing an observation unlinks it from its keyframe.
  void set_keyframe_pose(int keyframe, const Pose& T_world_keyframe);
  void set_point(int point, const Vec3& p_world);
  void remove_observation(int point, int keyframe);

  const std::vector<FeatureKeyframe>& keyframes() const { return keyframes_; }
  const std::vector<MapPoint>& points() const { return points_; }
  const PinholeCamera& camera() const { return camera_; }

 private:
  struct Match {
    int point = -1, keypoint = -1, distance = 0;
  };
  std::vector<int> points_of(const std::vector<int>& keyframes) const;
  /// Which keypoints may match a point: (keypoint index, the point, the point in the keyframe's frame).
  using KeypointTest = std::function<bool(std::size_t, const MapPoint&, const Vec3&)>;
  /// Projective search: each candidate point, taken into the keyframe by T_keyframe_world, is matched to
  /// the keypoint within the pass's radius that passes `usable` and has the closest descriptor (pass's
  /// Hamming and ratio tests); a keypoint goes to the point with the closest descriptor. `in_view` gets
  /// the candidates that project into the image.
  std::vector<Match> search(const FeatureKeyframe& kf, const Pose& T_keyframe_world, const SearchPass& pass,
                            const std::vector<int>& candidates, const KeypointTest& usable,
                            std::vector<int>* in_view) const;
  /// search() with the association's tests: keypoints with depth and no point yet, whose 3-D point (at the
  /// keyframe's pose) lies within max_point_distance of the map point.
  std::vector<Match> associate(const FeatureKeyframe& kf, const Pose& T_world_keyframe,
                               const SearchPass& pass, const std::vector<int>& candidates,
                               std::vector<int>* in_view) const;
  PoseRefinement refine(const FeatureKeyframe& kf, const std::vector<Match>& matches,
                        const Pose& guess) const;
  void commit(int kf_index, const std::vector<Match>& matches, const PoseRefinement& refinement,
              KeyframeStats& stats);
  void count_visible(const std::vector<int>& in_view, const Pose& T_world_keyframe);
  int add_new_points(int kf_index);
  void update_descriptor(MapPoint& point) const;
  /// fuse_loop one way: `points` (at their positions as the other side has them, taken into `to`'s frame by
  /// T_to_world) into keyframe `to`.
  void fuse_into(const std::vector<int>& points, int to, const Pose& T_to_world, LoopFusionStats& stats);
  /// Point `from` joins point `into` (observations of a keyframe `into` has already are dropped).
  void merge_point(int from, int into);
  int cull(const std::vector<int>& candidates);

  PinholeCamera camera_;
  FeatureMapConfig config_;
  std::vector<FeatureKeyframe> keyframes_;
  std::vector<MapPoint> points_;
};

}  // namespace fdslam::features
