#include "fdslam/place/point_cloud.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "fdslam/place/place_fields.hpp"

namespace fdslam::place {

namespace {

constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
constexpr int kKeyBits = 21;
constexpr std::int64_t kKeyOffset = std::int64_t{1} << (kKeyBits - 1);

/// A leaf coordinate packed in 63 bits (21 per axis); leaves beyond +-2^20 are clamped (at a 3 cm leaf that
/// is 31 km, far beyond any volume).
std::uint64_t leaf_key(const Vec3f& p, double inv_leaf) {
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const auto c = static_cast<std::int64_t>(std::floor(double(p[a]) * inv_leaf));
    const std::int64_t u = std::clamp<std::int64_t>(c + kKeyOffset, 0, (std::int64_t{1} << kKeyBits) - 1);
    key |= static_cast<std::uint64_t>(u) << (kKeyBits * a);
  }
  return key;
}

/// Open-addressing map from leaf key to a dense leaf number, sized for `capacity` distinct keys.
class LeafTable {
 public:
  explicit LeafTable(std::size_t capacity) {
    std::size_t size = 16;
    while (size < 2 * capacity) size *= 2;
    keys_.assign(size, kEmpty);
    ids_.resize(size);
    mask_ = size - 1;
  }
  /// The leaf number of `key`, adding it as number size() when new.
  std::uint32_t insert(std::uint64_t key) {
    std::size_t slot = (key * 0x9E3779B97F4A7C15ull >> 20) & mask_;
    while (keys_[slot] != kEmpty && keys_[slot] != key) slot = (slot + 1) & mask_;
    if (keys_[slot] == kEmpty) {
      keys_[slot] = key;
      ids_[slot] = count_++;
      order_.push_back(key);
    }
    return ids_[slot];
  }
  std::uint32_t size() const { return count_; }
  /// Keys in the order they were numbered.
  const std::vector<std::uint64_t>& keys() const { return order_; }

 private:
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> ids_;
  std::vector<std::uint64_t> order_;
  std::size_t mask_ = 0;
  std::uint32_t count_ = 0;
};

std::size_t count_leaves(const std::vector<Vec3f>& points, double leaf) {
  LeafTable table(points.size());
  const double inv = 1.0 / leaf;
  for (const Vec3f& p : points) table.insert(leaf_key(p, inv));
  return table.size();
}

/// The smallest leaf >= min_leaf (to about 1 %) with at most max_points occupied leaves. The count falls
/// about as 1 / leaf^2 on a surface, so each step scales the leaf by sqrt(count / max_points); once a leaf
/// fits, bisection between it and the last one that did not closes in on the budget.
double choose_leaf(const std::vector<Vec3f>& points, const CloudConfig& config) {
  double leaf = config.min_leaf, too_small = 0.0;
  std::size_t count = count_leaves(points, leaf);
  for (int step = 0; count > config.max_points && step < 64; ++step) {
    too_small = leaf;
    leaf *= std::sqrt(double(count) / double(config.max_points)) * 1.01;
    count = count_leaves(points, leaf);
  }
  for (int step = 0; too_small > 0.0 && step < 6 && leaf > 1.01 * too_small; ++step) {
    const double mid = 0.5 * (too_small + leaf);
    if (count_leaves(points, mid) <= config.max_points)
      leaf = mid;
    else
      too_small = mid;
  }
  return leaf;
}

ColouredCloud average_per_leaf(const ColouredCloud& dense, double leaf) {
  LeafTable table(dense.size());
  std::vector<std::uint32_t> leaf_of(dense.size());
  const double inv = 1.0 / leaf;
  for (std::size_t i = 0; i < dense.size(); ++i) leaf_of[i] = table.insert(leaf_key(dense.points[i], inv));
  const std::size_t n = table.size();
  std::vector<Eigen::Vector3d> sum_p(n, Eigen::Vector3d::Zero()), sum_c(n, Eigen::Vector3d::Zero()),
      sum_n(n, Eigen::Vector3d::Zero());
  std::vector<double> count(n, 0.0);
  for (std::size_t i = 0; i < dense.size(); ++i) {
    const std::uint32_t l = leaf_of[i];
    sum_p[l] += dense.points[i].cast<double>();
    sum_c[l] += dense.colours[i].cast<double>();
    sum_n[l] += dense.normals[i].cast<double>();
    count[l] += 1.0;
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return table.keys()[a] < table.keys()[b]; });
  ColouredCloud out;
  out.points.reserve(n);
  out.colours.reserve(n);
  out.normals.reserve(n);
  for (const std::uint32_t l : order) {
    out.points.push_back((sum_p[l] / count[l]).cast<float>());
    out.colours.push_back((sum_c[l] / count[l]).cast<float>());
    const double len = sum_n[l].norm();
    out.normals.push_back(len > 0.0 ? Vec3f((sum_n[l] / len).cast<float>()) : Vec3f::UnitZ());
  }
  return out;
}

}  // namespace

void CloudConfig::validate(const std::string& what) const {
  validate_fields(what, *this);
}

CloudExtraction downsample(const ColouredCloud& dense, const CloudConfig& config) {
  config.validate("cloud config");
  assert(dense.colours.size() == dense.size() && dense.normals.size() == dense.size());
  CloudExtraction result;
  result.surface_points = dense.size();
  result.leaf = dense.empty() ? config.min_leaf : choose_leaf(dense.points, config);
  if (!dense.empty()) result.cloud = average_per_leaf(dense, result.leaf);
  result.status = result.cloud.size() < config.min_points ? CloudStatus::TooSmall : CloudStatus::Ok;
  return result;
}

CloudExtraction extract_cloud(const map::TsdfVolume& volume, const CloudConfig& config) {
  const TriangleMesh crossings = volume.extract_point_cloud();
  ColouredCloud dense;
  dense.points = crossings.vertices;
  dense.normals = crossings.normals;
  dense.colours.reserve(crossings.colours.size());
  for (const auto& c : crossings.colours) dense.colours.push_back(c.cast<float>() / 255.0f);
  return downsample(dense, config);
}

ColouredCloud transformed(const ColouredCloud& cloud, const Pose& T_b_a) {
  const Eigen::Matrix3f R = T_b_a.rotation().cast<float>();
  const Vec3f t = T_b_a.translation().cast<float>();
  ColouredCloud out = cloud;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    out.points[i] = R * cloud.points[i] + t;
    out.normals[i] = R * cloud.normals[i];
  }
  return out;
}

}  // namespace fdslam::place
