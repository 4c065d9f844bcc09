#pragma once
// Retrieval of stored global descriptors (unit vectors) by Euclidean distance: a flat scan, one matrix-vector
// product per query. Measured (bench retrieval): a query against 1,000 descriptors of 256
// floats takes tens of microseconds here, so no approximate index is needed at the sizes a building-scale
// map reaches.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace fdslam::place {

struct IndexHit {
  std::int64_t id = 0;
  float distance = 0.0f;  ///< Euclidean, in [0, 2] for unit vectors
};

/// Not thread-safe for add(); nearest() is const and may run concurrently with other nearest() calls.
class GlobalIndex {
 public:
  explicit GlobalIndex(int dim) : dim_(dim) {}

  /// Stores a unit descriptor of length dim under `id`. Throws InputError for another length.
  void add(std::int64_t id, const Eigen::VectorXf& descriptor);
  /// The k nearest stored descriptors, nearest first (fewer when fewer are stored).
  std::vector<IndexHit> nearest(const Eigen::VectorXf& query, std::size_t k) const;

  std::size_t size() const { return ids_.size(); }
  int dim() const { return dim_; }

 private:
  int dim_;
  std::vector<std::int64_t> ids_;
  std::vector<float> data_;   ///< size() rows of dim_, row-major
  std::vector<float> norms_;  ///< squared norm of each row
};

}  // namespace fdslam::place
