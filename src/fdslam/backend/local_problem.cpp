#include "fdslam/backend/local_problem.hpp"

#include <algorithm>

namespace fdslam::backend {

namespace {

/// Maps feature-map keyframe ids to problem indices, adding keyframes on first use.
struct KeyframeIndex {
  std::vector<int> index;  // per feature-map keyframe, -1 = not in the problem
  int get(int kf, const features::FeatureMap& map, MapProblem& out, bool fixed) {
    int& i = index[static_cast<std::size_t>(kf)];
    if (i < 0) {
      i = static_cast<int>(out.keyframe_ids.size());
      out.keyframe_ids.push_back(kf);
      out.problem.T_world_keyframe.push_back(map.keyframes()[static_cast<std::size_t>(kf)].T_world_keyframe);
      out.problem.keyframe_fixed.push_back(fixed);
    }
    return i;
  }
};

backend::Observation to_observation(const features::FeatureKeyframe& kf, int keypoint, int kf_index,
                                    int point_index, double sigma_scale) {
  const auto k = static_cast<std::size_t>(keypoint);
  backend::Observation o;
  o.keyframe = kf_index;
  o.point = point_index;
  o.pixel = kf.features.pixel(k);
  o.depth = kf.features.depth(k);
  o.sigma_px = kf.features.sigma_px(k) * sigma_scale;
  return o;
}

}  // namespace

MapProblem make_problem(const features::FeatureMap& map, const std::vector<RelativePoseConstraint>& odometry,
                        int first_variable, double feature_sigma_scale) {
  MapProblem out;
  out.problem.camera = map.camera();
  const int n = static_cast<int>(map.keyframes().size());
  if (n == 0) return out;
  first_variable = std::max(first_variable, 1);
  KeyframeIndex kfs{std::vector<int>(static_cast<std::size_t>(n), -1)};
  for (int k = std::min(first_variable, n) - 1; k < n; ++k) kfs.get(k, map, out, k < first_variable);
  std::vector<char> taken(map.points().size(), 0);
  for (int k = first_variable; k < n; ++k)
    for (const int p : map.keyframes()[static_cast<std::size_t>(k)].point_of_keypoint) {
      if (p < 0 || taken[static_cast<std::size_t>(p)]) continue;
      const features::MapPoint& point = map.points()[static_cast<std::size_t>(p)];
      if (point.culled || point.observations.size() < 2) continue;
      taken[static_cast<std::size_t>(p)] = 1;
      const int pi = static_cast<int>(out.point_ids.size());
      out.point_ids.push_back(p);
      out.problem.p_world.push_back(point.p_world);
      for (const features::Observation& o : point.observations) {
        const int ki = kfs.get(o.keyframe, map, out, o.keyframe < first_variable);
        out.problem.observations.push_back(to_observation(
            map.keyframes()[static_cast<std::size_t>(o.keyframe)], o.keypoint, ki, pi, feature_sigma_scale));
        out.observation_point_ids.push_back(p);
        out.observation_keyframe_ids.push_back(o.keyframe);
      }
    }
  for (const RelativePoseConstraint& c : odometry) {
    if (c.from >= n || c.to >= n || std::max(c.from, c.to) < first_variable) continue;
    RelativePoseConstraint r = c;
    r.from = kfs.get(c.from, map, out, c.from < first_variable);
    r.to = kfs.get(c.to, map, out, c.to < first_variable);
    out.problem.relative_poses.push_back(r);
  }
  out.problem.keyframe_fixed[0] = out.problem.keyframe_fixed[0] || out.keyframe_ids[0] == 0;
  return out;
}

void apply_solution(const MapProblem& solved, const BaSummary& summary, features::FeatureMap& map) {
  if (!summary.usable) return;
  const BaProblem& p = solved.problem;
  for (std::size_t i = 0; i < solved.keyframe_ids.size(); ++i)
    if (!p.keyframe_fixed[i]) map.set_keyframe_pose(solved.keyframe_ids[i], p.T_world_keyframe[i]);
  for (std::size_t i = 0; i < solved.point_ids.size(); ++i) map.set_point(solved.point_ids[i], p.p_world[i]);
  for (std::size_t i = 0; i < p.observations.size(); ++i)
    if (!summary.observation_inlier[i])
      map.remove_observation(solved.observation_point_ids[i], solved.observation_keyframe_ids[i]);
}

}  // namespace fdslam::backend
