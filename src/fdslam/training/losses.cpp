// The two stages' losses: stage 1's N-tuple loss with the saliency's, stage 2's lazy quadruplet loss.
#include "fdslam/training/internal/training_parts.hpp"

namespace fdslam::place::training_internal {

namespace F = torch::nn::functional;

namespace {

torch::Tensor matrix_tensor(const Eigen::MatrixXf& m) {
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r = m;
  return torch::from_blob(const_cast<float*>(r.data()), {r.rows(), r.cols()}).clone();
}

}  // namespace

LocalLoss local_loss(const std::vector<torch::Tensor>& fa, const std::vector<torch::Tensor>& fb,
                     const std::vector<torch::Tensor>& sa, const std::vector<PairMatches>& pairs,
                     const LocalStageConfig& c) {
  LocalLoss out;
  std::vector<torch::Tensor> tuple_terms, saliency_terms;
  double correct = 0.0, anchors = 0.0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const torch::Tensor G = matrix_tensor(pairs[p].distance);
    const torch::Tensor pos = (G < c.positive_radius).to(torch::kFloat32);
    const torch::Tensor neg = (G > c.negative_radius).to(torch::kFloat32);
    const torch::Tensor D =
        torch::sqrt((fa[p].unsqueeze(1) - fb[p].unsqueeze(0)).pow(2).sum(2) + 1e-10);  // (A, A)
    const torch::Tensor pos_term = (pos * D).sum() / pos.sum().clamp_min(1.0);
    const torch::Tensor neg_term = (neg * torch::relu(c.margin - D)).sum() / neg.sum().clamp_min(1.0);
    tuple_terms.push_back(pos_term + c.negative_weight * neg_term);
    const torch::Tensor nearest = std::get<1>(D.detach().min(1));
    const torch::Tensor hit = pos.gather(1, nearest.unsqueeze(1)).squeeze(1);
    saliency_terms.push_back(F::binary_cross_entropy(sa[p].clamp(1e-6, 1.0 - 1e-6), hit));
    correct += hit.sum().item<double>();
    anchors += double(hit.numel());
  }
  const torch::Tensor tuple = torch::stack(tuple_terms).mean();
  const torch::Tensor saliency = torch::stack(saliency_terms).mean();
  out.total = tuple + c.saliency_weight * saliency;
  out.tuple = tuple.item<double>();
  out.saliency = saliency.item<double>();
  out.accuracy = anchors > 0 ? correct / anchors : 0.0;
  return out;
}

/// The lazy quadruplet loss (PointNetVLAD Eq. 4) on squared distances between the global descriptors `g`
/// of a tuple's members (query, its `positives` positives, the negatives, the other negative n* last):
/// L = max_n relu(m1 + min_p d(q, p) - d(q, n)) + max_n relu(m2 + min_p d(q, p) - d(n*, n)).
QuadrupletLoss quadruplet_loss(const torch::Tensor& g, std::size_t positives, std::size_t members,
                               const GlobalStageConfig& c) {
  const auto sq = [&](std::size_t x, std::size_t y) {
    return (g[std::int64_t(x)] - g[std::int64_t(y)]).pow(2).sum();
  };
  const std::size_t first_negative = 1 + positives, other = members - 1;
  std::vector<torch::Tensor> dp, dn, dother;
  for (std::size_t i = 1; i < first_negative; ++i) dp.push_back(sq(0, i));
  for (std::size_t i = first_negative; i < other; ++i) {
    dn.push_back(sq(0, i));
    dother.push_back(sq(other, i));
  }
  QuadrupletLoss l;
  const torch::Tensor delta_p = torch::stack(dp).min();
  l.first = torch::relu(c.margin1 + delta_p - torch::stack(dn)).max();
  l.second = torch::relu(c.margin2 + delta_p - torch::stack(dother)).max();
  l.total = l.first + l.second;
  l.hit = delta_p.item<double>() < torch::stack(dn).min().item<double>();
  return l;
}

}  // namespace fdslam::place::training_internal
