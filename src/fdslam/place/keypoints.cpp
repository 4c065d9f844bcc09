#include "fdslam/place/keypoints.hpp"

#include <cmath>
#include <limits>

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

cv::Mat points_from_depth(const cv::Mat& depth, const PinholeCamera& camera) {
  if (depth.type() != CV_32FC1 || depth.cols != camera.width || depth.rows != camera.height)
    throw InputError("points_from_depth: the depth image must be CV_32FC1 of the camera's size");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat points(depth.size(), CV_32FC3, cv::Scalar(nan, nan, nan));
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (!(z > 0.0f) || !std::isfinite(z)) continue;
      const Vec3 p = camera.unproject(u, v, z);
      points.at<cv::Vec3f>(v, u) = cv::Vec3f(float(p.x()), float(p.y()), float(p.z()));
    }
  return points;
}

}  // namespace fdslam::place
