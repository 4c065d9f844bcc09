#include "fdslam/place/keypoints.hpp"

#include <opencv2/features2d.hpp>

#include "fdslam/core/error.hpp"

namespace fdslam::place {

Correspondences match_mutual(const Keypoints3d& a, const Keypoints3d& b, const MatchConfig& config) {
  Correspondences c;
  if (a.size() == 0 || b.size() == 0) return c;
  if (a.descriptors.type() != b.descriptors.type() || a.descriptors.cols != b.descriptors.cols)
    throw InputError("match_mutual: descriptors of different types or lengths");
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
