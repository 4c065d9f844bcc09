#include "fdslam/place/keypoints.hpp"

#include <opencv2/features2d.hpp>

#include <array>
#include <set>

#include "fdslam/core/error.hpp"

namespace fdslam::place {

namespace {

/// Nearest row of `to` for each row of `from` (no cross check).
std::vector<int> nearest_rows(const cv::Mat& from, const cv::Mat& to, int norm) {
  cv::BFMatcher matcher(norm, /*crossCheck=*/false);
  std::vector<cv::DMatch> m;
  matcher.match(from, to, m);
  std::vector<int> nearest(std::size_t(from.rows), -1);
  for (const cv::DMatch& d : m) nearest[std::size_t(d.queryIdx)] = d.trainIdx;
  return nearest;
}

/// Pairs (i, j): keypoint i of `q` whose nearest among every point of `o` is j, and j's nearest among every
/// point of `q` is the same point as keypoint i.
std::vector<std::pair<Vec3, Vec3>> keypoints_to_every_point(const Keypoints3d& q, const Keypoints3d& o,
                                                            int norm) {
  const std::vector<int> ahead = nearest_rows(q.descriptors, o.every_descriptor, norm);
  cv::Mat back_rows(int(ahead.size()), o.every_descriptor.cols, o.every_descriptor.type());
  for (std::size_t i = 0; i < ahead.size(); ++i)
    o.every_descriptor.row(ahead[i]).copyTo(back_rows.row(int(i)));
  const std::vector<int> back = nearest_rows(back_rows, q.every_descriptor, norm);
  std::vector<std::pair<Vec3, Vec3>> pairs;
  for (std::size_t i = 0; i < ahead.size(); ++i)
    if (q.every_point[std::size_t(back[i])] == q.points[i])
      pairs.emplace_back(q.points[i], o.every_point[std::size_t(ahead[i])]);
  return pairs;
}

Correspondences match_every_point(const Keypoints3d& a, const Keypoints3d& b, int norm) {
  Correspondences c;
  std::set<std::array<double, 6>> seen;  // the same pair found from both views counts once
  const auto add = [&](const Vec3& pa, const Vec3& pb) {
    if (seen.insert({pa.x(), pa.y(), pa.z(), pb.x(), pb.y(), pb.z()}).second) c.add(pa, pb);
  };
  for (const auto& [pa, pb] : keypoints_to_every_point(a, b, norm)) add(pa, pb);
  for (const auto& [pb, pa] : keypoints_to_every_point(b, a, norm)) add(pa, pb);
  return c;
}

}  // namespace

Correspondences match_mutual(const Keypoints3d& a, const Keypoints3d& b, const MatchConfig& config) {
  Correspondences c;
  if (a.size() == 0 || b.size() == 0) return c;
  if (a.descriptors.type() != b.descriptors.type() || a.descriptors.cols != b.descriptors.cols)
    throw InputError("match_mutual: descriptors of different types or lengths");
  if (config.against_every_point && !a.every_point.empty() && !b.every_point.empty())
    return match_every_point(a, b, a.descriptors.type() == CV_8UC1 ? cv::NORM_HAMMING : cv::NORM_L2);
  const bool binary = a.descriptors.type() == CV_8UC1;
  cv::BFMatcher matcher(binary ? cv::NORM_HAMMING : cv::NORM_L2, /*crossCheck=*/true);
  std::vector<cv::DMatch> matches;
  matcher.match(a.descriptors, b.descriptors, matches);
  for (const cv::DMatch& m : matches) {
    if (binary && m.distance > config.max_hamming) continue;
    c.add(a.points[std::size_t(m.queryIdx)], b.points[std::size_t(m.trainIdx)]);
  }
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

}  // namespace fdslam::place
