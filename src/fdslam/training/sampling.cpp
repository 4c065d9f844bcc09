// Drawing what the network trains on: augmented views of the clouds, the anchors of a pair (stage 1), the
// tuples (stage 2), and which pairs and queries a training set offers.
#include <algorithm>
#include <numeric>

#include "fdslam/training/internal/training_parts.hpp"

namespace fdslam::place {
namespace training_internal {
namespace {

Mat3 rotation_about(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

bool is_negative(const TrainingSet& d, const OverlapTable& m, std::size_t a, std::size_t b,
                 double max_overlap) {
  return a != b && (d.clouds[a].sequence != d.clouds[b].sequence || m(a, b) < max_overlap);
}

}  // namespace

internal::NetInput draw_view(const TrainingCloud& c, const torch::Tensor& neighbours, const AugmentConfig& a,
                             Rng& rng) {
  std::uniform_real_distribution<double> yaw(-a.yaw, a.yaw);
  std::normal_distribution<double> tilt(0.0, a.tilt_sigma), jitter(0.0, a.jitter_sigma),
      colour(0.0, a.colour_sigma);
  const auto clipped = [&](std::normal_distribution<double>& d, double clip) {
    return std::clamp(d(rng), -clip, clip);
  };
  const Mat3 R = rotation_about(Vec3::UnitY(), yaw(rng)) *
                 rotation_about(Vec3::UnitZ(), clipped(tilt, a.tilt_clip)) *
                 rotation_about(Vec3::UnitY(), clipped(tilt, a.tilt_clip)) *
                 rotation_about(Vec3::UnitX(), clipped(tilt, a.tilt_clip));
  const Eigen::Matrix3f Rf = R.cast<float>();
  ColouredCloud aug;
  aug.points.reserve(c.cloud.size());
  aug.colours.reserve(c.cloud.size());
  for (std::size_t i = 0; i < c.cloud.size(); ++i) {
    Vec3f n(float(clipped(jitter, a.jitter_clip)), float(clipped(jitter, a.jitter_clip)),
            float(clipped(jitter, a.jitter_clip)));
    aug.points.push_back(Rf * c.cloud.points[i] + n);
    Vec3f col = c.cloud.colours[i];
    for (int k = 0; k < 3; ++k) col[k] = std::clamp(col[k] + float(colour(rng)), 0.0f, 1.0f);
    aug.colours.push_back(col);
  }
  // The neighbours of the clean cloud: a rotation keeps them, and the jitter is a fraction of the spacing.
  return internal::centred_input(aug, neighbours);
}

PairMatches match_pair(const TrainingCloud& a, const TrainingCloud& b, const LocalStageConfig& c, Rng& rng) {
  const Eigen::Matrix4f T_a_b = (a.T_world_cloud.inverse() * b.T_world_cloud).matrix().cast<float>();
  std::vector<Vec3f> b_in_a(b.cloud.size());
  for (std::size_t i = 0; i < b_in_a.size(); ++i)
    b_in_a[i] = T_a_b.topLeftCorner<3, 3>() * b.cloud.points[i] + T_a_b.topRightCorner<3, 1>();
  const internal::PointTree tree(b_in_a);
  std::vector<std::size_t> order(a.cloud.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  PairMatches m;
  const float r2 = float(c.positive_radius * c.positive_radius);
  for (const std::size_t i : order) {
    if (int(m.anchors.size()) >= c.anchors) break;
    std::uint32_t j = 0;
    float d2 = 0.0f;
    tree.knn(a.cloud.points[i], 1, &j, &d2);
    if (d2 > r2) continue;
    m.anchors.push_back(std::int64_t(i));
    m.matches.push_back(std::int64_t(j));
  }
  const std::size_t n = m.anchors.size();
  m.distance.resize(Eigen::Index(n), Eigen::Index(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      m.distance(Eigen::Index(i), Eigen::Index(j)) =
          (a.cloud.points[std::size_t(m.anchors[i])] - b_in_a[std::size_t(m.matches[j])]).norm();
  return m;
}

Tuple draw_tuple(const TrainingSet& d, const OverlapTable& m, std::size_t q, const GlobalStageConfig& c,
                 Rng& rng) {
  std::vector<std::size_t> pos, neg;
  for (std::size_t i = 0; i < d.clouds.size(); ++i) {
    if (i == q) continue;
    if (d.clouds[i].sequence == d.clouds[q].sequence && m(q, i) >= c.positive_overlap)
      pos.push_back(i);
    else if (is_negative(d, m, q, i, c.negative_overlap))
      neg.push_back(i);
  }
  if (int(pos.size()) < c.positives || int(neg.size()) < c.negatives + 1) return {};
  std::shuffle(pos.begin(), pos.end(), rng);
  std::shuffle(neg.begin(), neg.end(), rng);
  for (std::size_t tries = 0; tries < std::min<std::size_t>(neg.size(), 20); ++tries) {
    const std::size_t other = neg[tries];
    std::vector<std::size_t> same, rest;  // negatives of the query and of n*, by the query's sequence
    for (const std::size_t n : neg)
      if (is_negative(d, m, other, n, c.negative_overlap))
        (d.clouds[n].sequence == d.clouds[q].sequence ? same : rest).push_back(n);
    if (int(same.size() + rest.size()) < c.negatives) continue;
    Tuple t;
    t.query = q;
    t.other = other;
    t.positives.assign(pos.begin(), pos.begin() + c.positives);
    const std::size_t n_same = std::min<std::size_t>(same.size(), std::size_t(c.same_sequence_negatives));
    t.negatives.assign(same.begin(), same.begin() + std::ptrdiff_t(n_same));
    for (std::size_t i = 0; i < rest.size() && int(t.negatives.size()) < c.negatives; ++i)
      t.negatives.push_back(rest[i]);
    for (std::size_t i = n_same; i < same.size() && int(t.negatives.size()) < c.negatives; ++i)
      t.negatives.push_back(same[i]);
    return t;
  }
  return {};
}

}  // namespace training_internal

OverlapTable::OverlapTable(const std::vector<TrainingOverlap>& overlaps) {
  for (const TrainingOverlap& o : overlaps)
    larger_[{std::min(o.a, o.b), std::max(o.a, o.b)}] = std::max(o.a_in_b, o.b_in_a);
}

double OverlapTable::operator()(std::size_t a, std::size_t b) const {
  const auto it = larger_.find({std::min(a, b), std::max(a, b)});
  return it == larger_.end() ? 0.0 : it->second;
}

int epoch_steps(std::size_t items, int per_step, int steps_per_epoch) {
  const int full = int((items + std::size_t(per_step) - 1) / std::size_t(per_step));
  return steps_per_epoch > 0 ? std::min(full, steps_per_epoch) : full;
}

TrainingPlan plan_training(const TrainingSet& data, const TrainConfig& config) {
  TrainingPlan plan;
  for (const TrainingOverlap& o : data.overlaps) {
    const double v = std::max(o.a_in_b, o.b_in_a);
    if (o.a != o.b && v >= config.local.min_overlap && v <= config.local.max_overlap)
      plan.pairs.emplace_back(o.a, o.b);
  }
  const OverlapTable m(data.overlaps);
  training_internal::Rng rng(config.seed);
  for (std::size_t q = 0; q < data.clouds.size(); ++q)
    if (!training_internal::draw_tuple(data, m, q, config.global, rng).positives.empty()) plan.queries.push_back(q);
  return plan;
}

}  // namespace fdslam::place
