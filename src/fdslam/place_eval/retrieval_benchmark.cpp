#include "fdslam/place_eval/retrieval_benchmark.hpp"

#include <algorithm>
#include <random>

#include "fdslam/core/error.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/eval/stats.hpp"
#include "fdslam/place/global_index.hpp"
#include "fdslam/place_eval/place_eval_fields.hpp"

namespace fdslam::eval {

void RetrievalConfig::validate(const std::string& what) const {
  validate_fields(what, *this);
}

namespace {

/// Median time of one query against `n` random unit descriptors of length `dim`.
double query_time_ms(int dim, std::size_t n) {
  std::mt19937 rng(1);
  std::normal_distribution<float> g;
  place::GlobalIndex index(dim);
  const auto random_unit = [&] {
    Eigen::VectorXf v(dim);
    for (int i = 0; i < dim; ++i) v[i] = g(rng);
    return Eigen::VectorXf(v.normalized());
  };
  for (std::size_t i = 0; i < n; ++i) index.add(std::int64_t(i), random_unit());
  std::vector<double> ms;
  for (int i = 0; i < 200; ++i) {
    const Eigen::VectorXf q = random_unit();
    Stopwatch clock;
    const auto hits = index.nearest(q, 5);
    ms.push_back(clock.elapsed_ms());
    if (hits.empty()) throw std::logic_error("empty index");
  }
  return median(ms);
}

}  // namespace

RetrievalResult run_retrieval_benchmark(const place::TrainingSet& fragments,
                                        const place::DescriptorModel& model, const RetrievalConfig& config,
                                        const std::function<void(std::size_t, std::size_t)>& progress) {
  config.validate("retrieval benchmark");
  const std::size_t n = fragments.clouds.size();
  RetrievalResult r;
  r.fragments = n;
  std::vector<Eigen::VectorXf> global;
  std::vector<double> ms;
  for (std::size_t i = 0; i < n; ++i) {
    Stopwatch clock;
    global.push_back(model.describe(fragments.clouds[i].cloud).global);
    ms.push_back(clock.elapsed_ms());
    if (progress) progress(i + 1, n);
  }
  r.describe_ms = median(ms);
  const place::OverlapTable overlap(fragments.overlaps);
  const auto candidate = [&](std::size_t q, std::size_t i) {
    if (i == q) return false;
    if (fragments.clouds[i].sequence != fragments.clouds[q].sequence) return true;
    const std::size_t gap = i > q ? i - q : q - i;  // clouds of a sequence are stored in order
    return gap > config.skip_adjacent;
  };
  const auto is_true = [&](std::size_t q, std::size_t i) { return overlap(q, i) >= config.alpha; };
  place::GlobalIndex index(model.config().global_dim);
  for (std::size_t i = 0; i < n; ++i) index.add(std::int64_t(i), global[i]);
  std::size_t hit1 = 0, hit5 = 0;
  for (std::size_t q = 0; q < n; ++q) {
    bool has_true = false;
    for (std::size_t i = 0; i < n && !has_true; ++i) has_true = candidate(q, i) && is_true(q, i);
    if (!has_true) continue;
    ++r.queries;
    // The whole ranking, read until the 5th candidate: the same as an index of the candidates alone.
    std::size_t rank = 0;
    for (const place::IndexHit& h : index.nearest(global[q], n)) {
      const std::size_t i = std::size_t(h.id);
      if (!candidate(q, i)) continue;
      if (is_true(q, i)) {
        hit1 += rank == 0;
        ++hit5;
        break;
      }
      if (++rank == 5) break;
    }
  }
  if (r.queries == 0)
    throw InputError("retrieval benchmark: no fragment shares view (alpha " + std::to_string(config.alpha) +
                     ") with a fragment it may retrieve");
  r.recall_at_1 = double(hit1) / double(r.queries);
  r.recall_at_5 = double(hit5) / double(r.queries);
  r.query_ms = query_time_ms(model.config().global_dim, config.timing_size);
  return r;
}

}  // namespace fdslam::eval
