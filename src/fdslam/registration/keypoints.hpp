#pragma once
// What the relocalisation methods see of one RGB-D view, the 3-D keypoints they describe it by, and the
// matching of two keypoint sets into correspondences: one interface for ORB, FPFH and the learned
// descriptors, so that the benchmark and the pipeline can exchange them.
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/registration/ransac.hpp"

namespace fdslam::registration {

/// One RGB-D view: images of `camera`'s size.
struct RgbdView {
  cv::Mat colour;  ///< CV_8UC3, RGB
  cv::Mat depth;   ///< CV_32FC1, metres, 0 = invalid
  PinholeCamera camera;
};

/// 3-D keypoints (metres, in the view's camera frame) and one descriptor row per keypoint: CV_8UC1 rows are
/// binary (compared by Hamming distance), CV_32FC1 rows are vectors (compared by Euclidean distance).
struct Keypoints3d {
  std::vector<Vec3> points;
  cv::Mat descriptors;
  /// Optional: every described point (the keypoints among them) with its descriptor, of the same type as
  /// `descriptors`. MatchConfig::against_every_point matches keypoints against these. Empty: none.
  std::vector<Vec3> every_point;
  cv::Mat every_descriptor;

  std::size_t size() const { return points.size(); }
};

struct MatchConfig {
  int max_hamming = 80;  ///< binary descriptors farther apart than this (of 256 bits) are not matched
  /// Where both views carry every described point: a keypoint of either view is matched to its nearest
  /// among every point of the other, kept when that point's nearest among every point of the first view
  /// is the keypoint (mutual over all points, asked from the keypoints of both views). The keypoint need
  /// not be a keypoint of the other view as well, which NMS on two different clouds rarely repeats.
  bool against_every_point = true;
};

/// Mutual nearest neighbours in descriptor space (each is the other's nearest): p_a from `a`, p_b from `b`;
/// with MatchConfig::against_every_point and both views' every_point, as that field says. Throws
/// InputError when the two descriptor types or lengths differ.
Correspondences match_mutual(const Keypoints3d& a, const Keypoints3d& b, const MatchConfig& config = {});

/// Correspondences of several keypoint kinds of the same two views, pooled (a combined method), and the
/// rigid T_a_b that RANSAC finds among them.
struct Registration {
  std::size_t correspondences = 0;
  RigidEstimate estimate;
};
struct KeypointPair {
  const Keypoints3d* a = nullptr;
  const Keypoints3d* b = nullptr;
};
Registration register_keypoints(const std::vector<KeypointPair>& kinds, const MatchConfig& match,
                                const RansacConfig& ransac);

/// A way to describe a view by 3-D keypoints. describe() is const and thread-safe.
class KeypointMethod {
 public:
  virtual ~KeypointMethod() = default;
  virtual std::string name() const = 0;
  virtual Keypoints3d describe(const RgbdView& view) const = 0;
};

}  // namespace fdslam::registration
