#include "fdslam/features/feature_map.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <numbers>
#include <string>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/features/feature_fields.hpp"
#include "fdslam/features/keypoint_grid.hpp"

namespace fdslam::features {

namespace {

constexpr double kMinDepth = 0.1;  ///< m; points closer to a camera are not projected into it

void check_features(const KeyframeFeatures& f) {
  const std::size_t n = f.keypoints.size();
  if (f.p_camera.size() != n || (n > 0 && static_cast<std::size_t>(f.descriptors.rows) != n))
    throw InputError("FeatureMap::add_keyframe: " + std::to_string(n) + " keypoints but " +
                     std::to_string(f.descriptors.rows) + " descriptors and " +
                     std::to_string(f.p_camera.size()) + " points");
  if (n > 0 && (f.descriptors.type() != CV_8UC1 || f.descriptors.cols != 32))
    throw InputError("FeatureMap::add_keyframe: descriptors must be CV_8UC1 with 32 columns (ORB)");
}

double viewing_angle(const Pose& a, const Pose& b) {
  const double c = a.linear().col(2).dot(b.linear().col(2));
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace

void FeatureMapConfig::validate(const std::string& what) const {
  validate_fields(what, *this);
}

FeatureMap::FeatureMap(const PinholeCamera& camera, const FeatureMapConfig& config)
    : camera_(camera), config_(config) {
  camera_.validate("FeatureMap camera");
  config_.validate("FeatureMap config");
}

KeyframeStats FeatureMap::add_keyframe(const Pose& T_world_keyframe, KeyframeFeatures features) {
  if (!is_finite(T_world_keyframe)) throw InputError("FeatureMap::add_keyframe: the pose is not finite");
  check_features(features);
  FeatureKeyframe kf;
  kf.T_world_keyframe = T_world_keyframe;
  kf.point_of_keypoint.assign(features.size(), -1);
  kf.features = std::move(features);
  KeyframeStats stats;
  stats.keypoints = static_cast<int>(kf.features.size());
  stats.with_depth = static_cast<int>(kf.features.count_with_depth());

  const std::vector<int> candidates = points_of(neighbours(T_world_keyframe));
  std::vector<Match> matches =
      associate(kf, T_world_keyframe, config_.association.coarse, candidates, nullptr);
  PoseRefinement refinement = refine(kf, matches, T_world_keyframe);
  // Fine pass from the refined pose, or from the guess when the coarse pass found too few matches (its
  // strict descriptor tests fail on blurred or strongly rotated keyframes; dense odometry's guess is
  // usually good to a few pixels).
  const Pose from = refinement.ok ? refinement.T_world_camera : T_world_keyframe;
  std::vector<int> in_view;  // the candidates projecting into the image from the final search pose
  matches = associate(kf, from, config_.association.fine, candidates, &in_view);
  refinement = refine(kf, matches, from);
  stats.candidates = static_cast<int>(in_view.size());
  stats.matches = static_cast<int>(matches.size());
  stats.refined = refinement.ok;
  stats.T_world_keyframe_refined = refinement.T_world_camera;

  keyframes_.push_back(std::move(kf));
  const int index = static_cast<int>(keyframes_.size()) - 1;
  commit(index, matches, refinement, stats);
  count_visible(in_view, refinement.T_world_camera);
  stats.new_points = add_new_points(index);
  stats.culled_points = cull(in_view);
  return stats;
}

PoseRefinement FeatureMap::refine(const FeatureKeyframe& kf, const std::vector<Match>& matches,
                                  const Pose& guess) const {
  std::vector<Correspondence> correspondences;
  for (const Match& m : matches) {
    const auto k = static_cast<std::size_t>(m.keypoint);
    correspondences.push_back({points_[static_cast<std::size_t>(m.point)].p_world, kf.features.pixel(k),
                               kf.features.sigma_px(k), kf.features.depth(k)});
  }
  return refine_pose(camera_, correspondences, guess, config_.refinement);
}

std::vector<int> FeatureMap::neighbours(const Pose& T_world_camera, int exclude) const {
  const AssociationConfig& c = config_.association;
  const double max_angle = c.neighbour_max_angle_deg * std::numbers::pi / 180.0;
  std::vector<std::pair<double, int>> near;
  for (int i = 0; i < static_cast<int>(keyframes_.size()); ++i) {
    if (i == exclude) continue;
    const Pose& T = keyframes_[static_cast<std::size_t>(i)].T_world_keyframe;
    const double d = (T.translation() - T_world_camera.translation()).norm();
    if (d <= c.neighbour_radius && viewing_angle(T, T_world_camera) <= max_angle) near.emplace_back(d, i);
  }
  std::sort(near.begin(), near.end());
  std::vector<int> out;
  const int last = static_cast<int>(keyframes_.size()) - 1;
  if (last >= 0 && last != exclude) out.push_back(last);
  for (const auto& [d, i] : near) {
    if (static_cast<int>(out.size()) >= c.max_neighbours) break;
    if (i != last) out.push_back(i);
  }
  return out;
}

std::vector<int> FeatureMap::points_of(const std::vector<int>& keyframes) const {
  std::vector<char> seen(points_.size(), 0);
  std::vector<int> out;
  for (const int k : keyframes)
    for (const int p : keyframes_[static_cast<std::size_t>(k)].point_of_keypoint) {
      if (p < 0 || seen[static_cast<std::size_t>(p)] || points_[static_cast<std::size_t>(p)].culled) continue;
      seen[static_cast<std::size_t>(p)] = 1;
      out.push_back(p);
    }
  return out;
}

std::vector<FeatureMap::Match> FeatureMap::associate(const FeatureKeyframe& kf, const Pose& T_world_keyframe,
                                                     const SearchPass& pass,
                                                     const std::vector<int>& candidates,
                                                     std::vector<int>* in_view) const {
  const double max_distance = config_.association.max_point_distance;
  const auto usable = [&](std::size_t k, const MapPoint& point, const Vec3&) {
    return kf.features.has_depth(k) && kf.point_of_keypoint[k] < 0 &&  // test (1)
           (kf.T_world_keyframe * kf.features.p_camera[k] - point.p_world).norm() <= max_distance;  // (2)
  };
  return search(kf, T_world_keyframe.inverse(), pass, candidates, usable, in_view);
}

std::vector<FeatureMap::Match> FeatureMap::search(const FeatureKeyframe& kf, const Pose& T_keyframe_world,
                                                  const SearchPass& pass, const std::vector<int>& candidates,
                                                  const KeypointTest& usable,
                                                  std::vector<int>* in_view) const {
  const KeypointGrid grid(kf.features.keypoints, camera_.width, camera_.height);
  std::vector<int> owner(kf.features.size(), -1);  // per keypoint: the match that holds it
  std::vector<Match> matches;
  std::vector<int> scratch;
  for (const int p : candidates) {
    const MapPoint& point = points_[static_cast<std::size_t>(p)];
    const Vec3 p_kf = T_keyframe_world * point.p_world;
    if (p_kf.z() < kMinDepth) continue;
    const Vec2 uv = camera_.project(p_kf);
    if (!camera_.contains(uv)) continue;
    if (in_view) in_view->push_back(p);
    grid.query(uv.x(), uv.y(), pass.radius_px, scratch);
    int best = INT_MAX, second = INT_MAX, kp = -1;
    for (const int i : scratch) {
      if (!usable(static_cast<std::size_t>(i), point, p_kf)) continue;
      const int d = hamming(point.descriptor, kf.features.descriptors.row(i));
      if (d < best) {
        second = best;
        best = d;
        kp = i;
      } else if (d < second) {
        second = d;
      }
    }
    if (kp < 0 || best > pass.max_hamming) continue;                    // test (3)
    if (second != INT_MAX && best > pass.max_ratio * second) continue;  // ambiguous
    int& o = owner[static_cast<std::size_t>(kp)];
    if (o >= 0 && matches[static_cast<std::size_t>(o)].distance <= best) continue;
    if (o >= 0) {  // a closer descriptor takes the keypoint over
      matches[static_cast<std::size_t>(o)] = {p, kp, best};
    } else {
      o = static_cast<int>(matches.size());
      matches.push_back({p, kp, best});
    }
  }
  return matches;
}

}  // namespace fdslam::features
