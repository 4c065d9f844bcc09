// Descriptor matching (registration/keypoints.hpp): mutual nearest neighbours among keypoints, and the keypoints of
// both views matched against every described point of the other.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "fdslam/registration/keypoints.hpp"

namespace fdslam::registration {
namespace {

/// Unit descriptor rows (CV_32F).
cv::Mat rows(const std::vector<std::vector<float>>& r) {
  cv::Mat m(int(r.size()), int(r[0].size()), CV_32FC1);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const cv::Mat row(1, int(r[i].size()), CV_32FC1, const_cast<float*>(r[i].data()));
    cv::normalize(row, m.row(int(i)));
  }
  return m;
}

Vec3 point(int i, double view) {
  return Vec3(i, view, 0.0);
}

/// A view of four points with descriptors `d` (one row each); `keypoints` are among them.
Keypoints3d view(double id, const std::vector<std::vector<float>>& d, const std::vector<int>& keypoints) {
  Keypoints3d k;
  k.every_descriptor = rows(d);
  for (std::size_t i = 0; i < d.size(); ++i) k.every_point.push_back(point(int(i), id));
  for (int i : keypoints) {
    k.points.push_back(point(i, id));
    k.descriptors.push_back(k.every_descriptor.row(i));
  }
  return k;
}

/// The correspondences as (index in a, index in b), sorted.
std::vector<std::pair<int, int>> pairs_of(const Correspondences& c) {
  std::vector<std::pair<int, int>> p;
  for (std::size_t i = 0; i < c.size(); ++i) p.emplace_back(int(c.p_a[i].x()), int(c.p_b[i].x()));
  std::sort(p.begin(), p.end());
  return p;
}

const std::vector<std::vector<float>> kBasis = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
const std::vector<std::vector<float>> kNearBasis = {
    {1, 0.1f, 0, 0}, {0, 1, 0.1f, 0}, {0, 0, 1, 0.1f}, {0.1f, 0, 0, 1}};

TEST(Matching, AgainstEveryPointFindsPointsThatAreNotKeypointsOfTheOtherView) {
  // The two views' keypoints are different points: among keypoints alone no pair is right.
  const Keypoints3d a = view(0, kBasis, {0, 1}), b = view(1, kNearBasis, {2, 3});
  MatchConfig config;
  config.against_every_point = false;
  for (const auto& [i, j] : pairs_of(match_mutual(a, b, config))) {
    EXPECT_TRUE(i == 0 || i == 1);
    EXPECT_TRUE(j == 2 || j == 3);
  }
  config.against_every_point = true;
  const std::vector<std::pair<int, int>> expected = {{0, 0}, {1, 1}, {2, 2}, {3, 3}};
  EXPECT_EQ(pairs_of(match_mutual(a, b, config)), expected);
}

TEST(Matching, AgainstEveryPointKeepsOnlyMutualNeighbours) {
  // a's keypoint 0 is nearest to b's point 0, but b's point 0 is nearer to a's point 1: no match. b's
  // keypoint 2 and a's point 2 are each other's nearest.
  const Keypoints3d a = view(0, {{1, 0, 0, 0}, {1, 0.5f, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}, {0});
  const Keypoints3d b = view(1, {{1, 0.6f, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0.1f}, {0, 0.1f, 0, 1}}, {2});
  MatchConfig config;
  config.against_every_point = true;
  const std::vector<std::pair<int, int>> expected = {{2, 2}};
  EXPECT_EQ(pairs_of(match_mutual(a, b, config)), expected);
}

TEST(Matching, APairFoundFromBothViewsCountsOnce) {
  const Keypoints3d a = view(0, kBasis, {0}), b = view(1, kNearBasis, {0});
  MatchConfig config;
  config.against_every_point = true;
  const std::vector<std::pair<int, int>> expected = {{0, 0}};
  EXPECT_EQ(pairs_of(match_mutual(a, b, config)), expected);
}

TEST(Matching, ViewsWithoutEveryPointAreMatchedAmongKeypoints) {
  Keypoints3d a = view(0, kBasis, {0, 1, 2, 3}), b = view(1, kNearBasis, {0, 1, 2, 3});
  b.every_point.clear();  // e.g. ORB keypoints: nothing but the keypoints
  b.every_descriptor = cv::Mat();
  MatchConfig config;
  config.against_every_point = true;
  const std::vector<std::pair<int, int>> expected = {{0, 0}, {1, 1}, {2, 2}, {3, 3}};
  EXPECT_EQ(pairs_of(match_mutual(a, b, config)), expected);
}

}  // namespace
}  // namespace fdslam::registration
