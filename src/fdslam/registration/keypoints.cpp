#include "fdslam/registration/keypoints.hpp"

#include <opencv2/features2d.hpp>

#include <algorithm>
#include <array>
#include <set>

#include "fdslam/core/error.hpp"

namespace fdslam::registration {

namespace {

/// How two descriptor sets are compared, and which matches are too far apart to keep.
struct Metric {
  bool binary = false;  ///< CV_8UC1 rows (Hamming distance); else vectors (Euclidean)
  int max_hamming = 0;
  int norm() const { return binary ? cv::NORM_HAMMING : cv::NORM_L2; }
  bool too_far(const cv::DMatch& m) const { return binary && m.distance > max_hamming; }
};

/// The nearest row of `to` for each row of `from` (no cross check).
std::vector<cv::DMatch> nearest_rows(const cv::Mat& from, const cv::Mat& to, const Metric& metric) {
  cv::BFMatcher matcher(metric.norm(), /*crossCheck=*/false);
  std::vector<cv::DMatch> m;
  matcher.match(from, to, m);
  std::sort(m.begin(), m.end(), [](const auto& x, const auto& y) { return x.queryIdx < y.queryIdx; });
  return m;
}

/// Pairs (i, j): keypoint i of `q` whose nearest among every point of `o` is j, and j's nearest among every
/// point of `q` is the same point as keypoint i.
std::vector<std::pair<Vec3, Vec3>> keypoints_to_every_point(const Keypoints3d& q, const Keypoints3d& o,
                                                            const Metric& metric) {
  const std::vector<cv::DMatch> ahead = nearest_rows(q.descriptors, o.every_descriptor, metric);
  cv::Mat back_rows(int(ahead.size()), o.every_descriptor.cols, o.every_descriptor.type());
  for (std::size_t i = 0; i < ahead.size(); ++i)
    o.every_descriptor.row(ahead[i].trainIdx).copyTo(back_rows.row(int(i)));
  const std::vector<cv::DMatch> back = nearest_rows(back_rows, q.every_descriptor, metric);
  std::vector<std::pair<Vec3, Vec3>> pairs;
  for (std::size_t i = 0; i < ahead.size(); ++i) {
    const auto k = std::size_t(ahead[i].queryIdx);
    if (!metric.too_far(ahead[i]) && q.every_point[std::size_t(back[i].trainIdx)] == q.points[k])
      pairs.emplace_back(q.points[k], o.every_point[std::size_t(ahead[i].trainIdx)]);
  }
  return pairs;
}

Correspondences match_every_point(const Keypoints3d& a, const Keypoints3d& b, const Metric& metric) {
  Correspondences c;
  std::set<std::array<double, 6>> seen;  // the same pair found from both views counts once
  const auto add = [&](const Vec3& pa, const Vec3& pb) {
    if (seen.insert({pa.x(), pa.y(), pa.z(), pb.x(), pb.y(), pb.z()}).second) c.add(pa, pb);
  };
  for (const auto& [pa, pb] : keypoints_to_every_point(a, b, metric)) add(pa, pb);
  for (const auto& [pb, pa] : keypoints_to_every_point(b, a, metric)) add(pa, pb);
  return c;
}

}  // namespace

Correspondences match_mutual(const Keypoints3d& a, const Keypoints3d& b, const MatchConfig& config) {
  Correspondences c;
  if (a.size() == 0 || b.size() == 0) return c;
  if (a.descriptors.type() != b.descriptors.type() || a.descriptors.cols != b.descriptors.cols)
    throw InputError("match_mutual: descriptors of different types or lengths");
  const Metric metric{a.descriptors.type() == CV_8UC1, config.max_hamming};
  if (config.against_every_point && !a.every_point.empty() && !b.every_point.empty())
    return match_every_point(a, b, metric);
  cv::BFMatcher matcher(metric.norm(), /*crossCheck=*/true);
  std::vector<cv::DMatch> matches;
  matcher.match(a.descriptors, b.descriptors, matches);
  for (const cv::DMatch& m : matches)
    if (!metric.too_far(m)) c.add(a.points[std::size_t(m.queryIdx)], b.points[std::size_t(m.trainIdx)]);
  return c;
}

Registration register_keypoints(const std::vector<KeypointPair>& kinds, const MatchConfig& match,
                                const RansacConfig& ransac) {
  Correspondences pooled;
  for (const KeypointPair& k : kinds) pooled.append(match_mutual(*k.a, *k.b, match));
  Registration r;
  r.correspondences = pooled.size();
  r.estimate = estimate_rigid_ransac(pooled, ransac);
  return r;
}

}  // namespace fdslam::registration
