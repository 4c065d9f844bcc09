// FeatureMap::fuse_loop: the points of two keyframes that a loop (or relocalisation) ties, made one.
#include <algorithm>
#include <string>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/features/feature_map.hpp"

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
  // The association's search, with keypoints that have a point allowed (they may merge) and the 3-D test
  // in `to`'s frame through the loop.
  const double max_distance = config_.loop_fusion.max_point_distance;
  const auto usable = [&](std::size_t k, const MapPoint&, const Vec3& p_to) {
    return target.features.has_depth(k) && (target.features.p_camera[k] - p_to).norm() <= max_distance;
  };
  const std::vector<Match> matches =
      search(target, T_to_world, config_.loop_fusion.search, points, usable, nullptr);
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
