// FeatureMap: committing a keyframe's matches, new points, culling, and updates after optimisation.
#include <algorithm>
#include <string>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/features/feature_map.hpp"

namespace fdslam::features {

void FeatureMap::commit(int kf_index, const std::vector<Match>& matches, const PoseRefinement& refinement,
                        KeyframeStats& stats) {
  if (!refinement.ok) return;  // an unverified association is not committed: odometry holds the keyframe
  FeatureKeyframe& kf = keyframes_[static_cast<std::size_t>(kf_index)];
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (!refinement.inlier[i]) continue;
    MapPoint& point = points_[static_cast<std::size_t>(matches[i].point)];
    point.observations.push_back({kf_index, matches[i].keypoint});
    ++point.found;
    kf.point_of_keypoint[static_cast<std::size_t>(matches[i].keypoint)] = matches[i].point;
    update_descriptor(point);
    ++stats.inliers;
  }
}

void FeatureMap::count_visible(const std::vector<int>& in_view, const Pose& T_world_keyframe) {
  const Pose T_keyframe_world = T_world_keyframe.inverse();
  for (const int p : in_view) {
    const Vec3 p_kf = T_keyframe_world * points_[static_cast<std::size_t>(p)].p_world;
    if (p_kf.z() > 0.0 && camera_.contains(camera_.project(p_kf)))
      ++points_[static_cast<std::size_t>(p)].visible;
  }
}

int FeatureMap::add_new_points(int kf_index) {
  FeatureKeyframe& kf = keyframes_[static_cast<std::size_t>(kf_index)];
  int added = 0;
  for (std::size_t k = 0; k < kf.features.size(); ++k) {
    if (!kf.features.has_depth(k) || kf.point_of_keypoint[k] >= 0) continue;
    MapPoint point;
    point.p_world = kf.T_world_keyframe * kf.features.p_camera[k];
    point.descriptor = kf.features.descriptors.row(static_cast<int>(k)).clone();
    point.observations.push_back({kf_index, static_cast<int>(k)});
    point.visible = point.found = 1;
    kf.point_of_keypoint[k] = static_cast<int>(points_.size());
    points_.push_back(std::move(point));
    ++added;
  }
  return added;
}

int FeatureMap::cull(const std::vector<int>& candidates) {
  const CullingConfig& c = config_.culling;
  int culled = 0;
  for (const int p : candidates) {
    MapPoint& point = points_[static_cast<std::size_t>(p)];
    if (point.culled || point.visible < c.min_visible) continue;
    if (point.found >= c.min_found_ratio * point.visible) continue;
    for (const Observation& o : point.observations)
      keyframes_[static_cast<std::size_t>(o.keyframe)]
          .point_of_keypoint[static_cast<std::size_t>(o.keypoint)] = -1;
    point.observations.clear();
    point.culled = true;
    ++culled;
  }
  return culled;
}

void FeatureMap::update_descriptor(MapPoint& point) const {
  const std::size_t n = point.observations.size();
  if (n < 3) return;  // with one or two observations either descriptor is the median
  std::vector<cv::Mat> d;
  for (const Observation& o : point.observations)
    d.push_back(keyframes_[static_cast<std::size_t>(o.keyframe)].features.descriptors.row(o.keypoint));
  int best = 0, best_median = 1 << 30;
  std::vector<int> dist(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) dist[j] = i == j ? 0 : hamming(d[i], d[j]);
    std::nth_element(dist.begin(), dist.begin() + static_cast<long>(n / 2), dist.end());
    if (dist[n / 2] < best_median) {
      best_median = dist[n / 2];
      best = static_cast<int>(i);
    }
  }
  point.descriptor = d[static_cast<std::size_t>(best)].clone();
}

void FeatureMap::set_keyframe_pose(int keyframe, const Pose& T_world_keyframe) {
  if (!is_finite(T_world_keyframe)) throw InputError("FeatureMap::set_keyframe_pose: the pose is not finite");
  keyframes_.at(static_cast<std::size_t>(keyframe)).T_world_keyframe = T_world_keyframe;
}

void FeatureMap::set_point(int point, const Vec3& p_world) {
  if (!p_world.allFinite()) throw InputError("FeatureMap::set_point: the position is not finite");
  points_.at(static_cast<std::size_t>(point)).p_world = p_world;
}

void FeatureMap::remove_observation(int point, int keyframe) {
  MapPoint& p = points_.at(static_cast<std::size_t>(point));
  const auto it = std::find_if(p.observations.begin(), p.observations.end(),
                               [&](const Observation& o) { return o.keyframe == keyframe; });
  if (it == p.observations.end()) return;
  keyframes_[static_cast<std::size_t>(keyframe)].point_of_keypoint[static_cast<std::size_t>(it->keypoint)] =
      -1;
  p.observations.erase(it);
  if (p.observations.empty()) p.culled = true;
  update_descriptor(p);
}

}  // namespace fdslam::features
