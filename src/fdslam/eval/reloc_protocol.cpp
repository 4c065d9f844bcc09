#include "fdslam/eval/reloc_protocol.hpp"

#include <algorithm>
#include <random>

#include "fdslam/core/se3.hpp"
#include "fdslam/eval/eval_fields.hpp"
#include "fdslam/eval/stats.hpp"

namespace fdslam::eval {

void RelocProtocol::validate(const std::string& what) const {
  validate_fields(what, *this);
}

std::vector<std::size_t> select_frames(const std::vector<Pose>& poses, const RelocProtocol& protocol) {
  std::vector<std::size_t> selected;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (!selected.empty()) {
      const Pose d = poses[selected.back()].inverse() * poses[i];
      if (rotation_angle(d.linear()) < protocol.min_rotation &&
          d.translation().norm() < protocol.min_translation)
        continue;
    }
    selected.push_back(i);
  }
  return selected;
}

std::vector<FramePair> draw_covisible_pairs(const std::vector<std::size_t>& selected,
                                            const std::vector<Pose>& poses,
                                            const std::function<cv::Mat(std::size_t)>& depth_of,
                                            const PinholeCamera& camera, const RelocProtocol& protocol) {
  protocol.validate("relocalisation protocol");
  std::vector<cv::Mat> depth(selected.size());
  for (std::size_t k = 0; k < selected.size(); ++k) depth[k] = depth_of(selected[k]);
  std::vector<FramePair> pairs;
  for (std::size_t i = 0; i < selected.size(); ++i)
    for (std::size_t j = i + 1; j < selected.size(); ++j) {
      const Pose T_a_b = poses[selected[i]].inverse() * poses[selected[j]];
      // Cameras looking apart by more than 100 degrees cannot see 40 % of the same points.
      if (rotation_angle(T_a_b.linear()) > 1.75) continue;
      const Covisibility c = covisibility(depth[i], depth[j], camera, T_a_b, protocol.covisibility);
      if (c.shares_view(protocol.covisibility.alpha))
        pairs.push_back({selected[i], selected[j], c.fraction()});
    }
  std::mt19937_64 rng(protocol.seed);
  std::shuffle(pairs.begin(), pairs.end(), rng);
  if (pairs.size() > protocol.max_pairs) pairs.resize(protocol.max_pairs);
  std::sort(pairs.begin(), pairs.end(),
            [](const auto& x, const auto& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  return pairs;
}

PairOutcome score_pair(const Pose& T_a_b_estimate, const Pose& T_a_b_true, bool estimated) {
  PairOutcome o;
  o.estimated = estimated;
  o.translation_error = (T_a_b_estimate.translation() - T_a_b_true.translation()).norm();
  o.rotation_error = rotation_angle(T_a_b_estimate.linear().transpose() * T_a_b_true.linear());
  return o;
}

MethodSummary summarise(const std::vector<PairOutcome>& outcomes, const RelocProtocol& protocol) {
  MethodSummary s;
  s.pairs = outcomes.size();
  if (outcomes.empty()) return s;
  std::size_t ok = 0;
  std::vector<double> translation, rotation, ms, inliers;
  for (const PairOutcome& o : outcomes) {
    s.estimated += o.estimated;
    ok += o.rotation_error < protocol.success_rotation && o.translation_error < protocol.success_translation;
    translation.push_back(o.translation_error);
    rotation.push_back(o.rotation_error);
    ms.push_back(o.ms);
    inliers.push_back(double(o.inliers));
  }
  s.success_rate = double(ok) / double(outcomes.size());
  s.trans_rmse = compute_stats(std::move(translation)).rmse;
  s.rot_rmse_deg = compute_stats(std::move(rotation)).rmse * 180.0 / M_PI;
  s.ms_per_pair = median(std::move(ms));
  s.median_inliers = median(std::move(inliers));
  return s;
}

}  // namespace fdslam::eval
