#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "fdslam/core/error.hpp"
#include "fdslam/place/global_index.hpp"

namespace fdslam::place {
namespace {

TEST(GlobalIndex, FindsTheNearestAsABruteForceScanDoes) {
  std::mt19937 rng(3);
  std::normal_distribution<float> g;
  const auto unit = [&] {
    Eigen::VectorXf v(32);
    for (int i = 0; i < 32; ++i) v[i] = g(rng);
    return Eigen::VectorXf(v.normalized());
  };
  GlobalIndex index(32);
  std::vector<Eigen::VectorXf> stored;
  for (int i = 0; i < 300; ++i) {
    stored.push_back(unit());
    index.add(1000 + i, stored.back());
  }
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXf q = unit();
    std::vector<std::pair<float, int>> brute;
    for (int i = 0; i < 300; ++i) brute.emplace_back((stored[std::size_t(i)] - q).norm(), 1000 + i);
    std::sort(brute.begin(), brute.end());
    const auto hits = index.nearest(q, 5);
    ASSERT_EQ(hits.size(), 5u);
    for (std::size_t k = 0; k < 5; ++k) {
      EXPECT_EQ(hits[k].id, brute[k].second);
      EXPECT_NEAR(hits[k].distance, brute[k].first, 1e-5f);
    }
  }
  EXPECT_EQ(index.nearest(unit(), 1000).size(), 300u);
  EXPECT_THROW(index.add(1, Eigen::VectorXf::Zero(31)), InputError);
  EXPECT_THROW(index.nearest(Eigen::VectorXf::Zero(33), 1), InputError);
}

}  // namespace
}  // namespace fdslam::place
