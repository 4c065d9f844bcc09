#include "fdslam/place/global_index.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "fdslam/core/error.hpp"

namespace fdslam::place {

void GlobalIndex::add(std::int64_t id, const Eigen::VectorXf& descriptor) {
  if (descriptor.size() != dim_)
    throw InputError("global index: a descriptor of " + std::to_string(descriptor.size()) +
                     " entries, the index holds " + std::to_string(dim_));
  ids_.push_back(id);
  data_.insert(data_.end(), descriptor.data(), descriptor.data() + dim_);
}

std::vector<IndexHit> GlobalIndex::nearest(const Eigen::VectorXf& query, std::size_t k) const {
  if (query.size() != dim_)
    throw InputError("global index: a query of " + std::to_string(query.size()) +
                     " entries, the index holds " + std::to_string(dim_));
  const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> stored(
      data_.data(), Eigen::Index(ids_.size()), dim_);
  // |q - d|^2 = |q|^2 + |d|^2 - 2 q.d, with the stored norms ~1 but not assumed.
  const Eigen::VectorXf dots = stored * query;
  const Eigen::VectorXf norms = stored.rowwise().squaredNorm();
  const float qq = query.squaredNorm();
  std::vector<std::size_t> order(ids_.size());
  std::iota(order.begin(), order.end(), 0);
  k = std::min(k, order.size());
  const auto d2 = [&](std::size_t i) { return qq + norms[Eigen::Index(i)] - 2.0f * dots[Eigen::Index(i)]; };
  std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(k), order.end(),
                    [&](std::size_t a, std::size_t b) { return d2(a) < d2(b); });
  std::vector<IndexHit> hits;
  for (std::size_t i = 0; i < k; ++i)
    hits.push_back({ids_[order[i]], std::sqrt(std::max(0.0f, d2(order[i])))});
  return hits;
}

}  // namespace fdslam::place
