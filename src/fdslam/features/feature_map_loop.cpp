// FeatureMap::fuse_loop: the points of two keyframes that a loop (or relocalisation) ties, made one.
#include <algorithm>
#include <climits>
#include <string>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/features/feature_map.hpp"
#include "fdslam/features/keypoint_grid.hpp"

namespace fdslam::features {

LoopFusionStats FeatureMap::fuse_loop(int a, int b, const Pose& T_a_b) {
  const int n = static_cast<int>(keyframes_.size());
  if (a < 0 || b < 0 || a >= n || b >= n || a == b)
    throw InputError("FeatureMap::fuse_loop: keyframes " + std::to_string(a) + " and " + std::to_string(b) +
                     " (the map has " + std::to_string(n) + ")");
  if (!is_finite(T_a_b)) throw InputError("FeatureMap::fuse_loop: the pose is not finite");
  // Each side: the keyframe and its neighbours at their current poses (drift moves them together).
  const auto side = [&](int k, int other) {
    std::vector<int> s = {k};
    for (const int j : neighbours(keyframes_[std::size_t(k)].T_world_keyframe, k))
      if (j != other && static_cast<int>(s.size()) <= config_.loop_fusion.neighbours) s.push_back(j);
    return s;
  };
  const std::vector<int> side_a = side(a, b), side_b = side(b, a);
  const auto in = [](const std::vector<int>& s, int k) {
    return std::find(s.begin(), s.end(), k) != s.end();
  };
  const Pose& T_world_a = keyframes_[std::size_t(a)].T_world_keyframe;
  const Pose& T_world_b = keyframes_[std::size_t(b)].T_world_keyframe;
  // World as side `from` sees it -> world as side `to` sees it, through the loop.
  const Pose T_b_world_a = T_world_b * T_a_b.inverse() * T_world_a.inverse();
  LoopFusionStats stats;
  for (const int t : side_a)
    if (!in(side_b, t))
      fuse_into(points_of(side_b), t,
                keyframes_[std::size_t(t)].T_world_keyframe.inverse() * T_b_world_a.inverse(), stats);
  for (const int t : side_b)
    if (!in(side_a, t))
      fuse_into(points_of(side_a), t, keyframes_[std::size_t(t)].T_world_keyframe.inverse() * T_b_world_a,
                stats);
  return stats;
}

void FeatureMap::fuse_into(const std::vector<int>& points, int to, const Pose& T_to_world,
                           LoopFusionStats& stats) {
  const FeatureKeyframe& target = keyframes_[static_cast<std::size_t>(to)];
  const KeypointGrid grid(target.features.keypoints, camera_.width, camera_.height);
  // Each keypoint of `to` goes to the point with the closest descriptor (as the association does).
  std::vector<Match> matches;
  std::vector<int> owner(target.features.size(), -1), scratch;
  for (const int p : points) {
    if (points_[static_cast<std::size_t>(p)].culled) continue;
    const MapPoint& point = points_[static_cast<std::size_t>(p)];
    const Vec3 p_to = T_to_world * point.p_world;
    if (p_to.z() < 0.1) continue;
    const Vec2 uv = camera_.project(p_to);
    if (!camera_.contains(uv)) continue;
    int distance = 0;
    const int kp = loop_keypoint(target, grid, point, p_to, uv, scratch, distance);
    if (kp < 0) continue;
    int& o = owner[static_cast<std::size_t>(kp)];
    if (o >= 0 && matches[static_cast<std::size_t>(o)].distance <= distance) continue;
    if (o >= 0) {
      matches[static_cast<std::size_t>(o)] = {p, kp, distance};
    } else {
      o = static_cast<int>(matches.size());
      matches.push_back({p, kp, distance});
    }
  }
  const auto observed_by = [&](int point, int keyframe) {
    for (const Observation& o : points_[static_cast<std::size_t>(point)].observations)
      if (o.keyframe == keyframe) return true;
    return false;
  };
  const auto shares_a_keyframe = [&](int p, int q) {
    for (const Observation& o : points_[static_cast<std::size_t>(p)].observations)
      if (observed_by(q, o.keyframe)) return true;
    return false;
  };
  for (const Match& m : matches) {
    const int p = m.point, q = target.point_of_keypoint[static_cast<std::size_t>(m.keypoint)];
    if (q == p || points_[static_cast<std::size_t>(p)].culled) continue;  // tied already, or merged away
    // A point seen by `to` elsewhere, or two points seen by one keyframe, are other points: no fusion.
    if (observed_by(p, to) || (q >= 0 && shares_a_keyframe(p, q))) continue;
    ++stats.matched;
    if (q >= 0) {
      const bool keep_q = points_[static_cast<std::size_t>(q)].observations.size() >=
                          points_[static_cast<std::size_t>(p)].observations.size();
      keep_q ? merge_point(p, q) : merge_point(q, p);
      ++stats.merged;
      continue;
    }
    MapPoint& joined = points_[static_cast<std::size_t>(p)];
    joined.observations.push_back({to, m.keypoint});
    ++joined.found;
    keyframes_[static_cast<std::size_t>(to)].point_of_keypoint[static_cast<std::size_t>(m.keypoint)] = p;
    update_descriptor(joined);
    ++stats.added;
  }
}

int FeatureMap::loop_keypoint(const FeatureKeyframe& kf, const KeypointGrid& grid, const MapPoint& point,
                              const Vec3& p_kf, const Vec2& uv, std::vector<int>& scratch,
                              int& distance) const {
  const SearchPass& pass = config_.loop_fusion.search;
  grid.query(uv.x(), uv.y(), pass.radius_px, scratch);
  int best = INT_MAX, second = INT_MAX, best_kp = -1;
  for (const int i : scratch) {
    const auto k = static_cast<std::size_t>(i);
    if (!kf.features.has_depth(k)) continue;
    if ((kf.features.p_camera[k] - p_kf).norm() > config_.loop_fusion.max_point_distance) continue;
    const int d = hamming(point.descriptor, kf.features.descriptors.row(i));
    if (d < best) {
      second = best;
      best = d;
      best_kp = i;
    } else if (d < second) {
      second = d;
    }
  }
  if (best_kp < 0 || best > pass.max_hamming) return -1;
  if (second != INT_MAX && best > pass.max_ratio * second) return -1;
  distance = best;
  return best_kp;
}

void FeatureMap::merge_point(int from, int into) {
  MapPoint& gone = points_[static_cast<std::size_t>(from)];
  MapPoint& kept = points_[static_cast<std::size_t>(into)];
  for (const Observation& o : gone.observations) {
    int& link = keyframes_[static_cast<std::size_t>(o.keyframe)]
                    .point_of_keypoint[static_cast<std::size_t>(o.keypoint)];
    bool duplicate = false;
    for (const Observation& k : kept.observations) duplicate |= k.keyframe == o.keyframe;
    if (duplicate) {
      link = -1;
      continue;
    }
    kept.observations.push_back(o);
    link = into;
  }
  kept.visible += gone.visible;
  kept.found += gone.found;
  gone.observations.clear();
  gone.culled = true;
  update_descriptor(kept);
}

}  // namespace fdslam::features
