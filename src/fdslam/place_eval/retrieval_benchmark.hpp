#pragma once
// The retrieval benchmark of the global descriptor (`fdslam bench retrieval`): fragments with ground truth
// (fragment_dataset.hpp) are described, each is a query against all others, and a query's true neighbours
// are the fragments it shares view with. Recall@K: the share of queries with a true neighbour among their
// K nearest descriptors.
#include <cstddef>
#include <functional>
#include <string>

#include "fdslam/place/descriptor_model.hpp"
#include "fdslam/training/training.hpp"

namespace fdslam::eval {

struct RetrievalConfig {
  double alpha = 0.4;              ///< a true neighbour shares view: larger overlap >= alpha
  std::size_t skip_adjacent = 1;   ///< fragments this close in the same sequence are not candidates (a
                                   ///< loop search skips the sub-maps it has just left)
  std::size_t timing_size = 1000;  ///< descriptors stored for the query-time measurement
  void validate(const std::string& what) const;
};

struct RetrievalResult {
  std::size_t fragments = 0;
  std::size_t queries = 0;  ///< fragments with a true neighbour among their candidates
  double recall_at_1 = 0.0, recall_at_5 = 0.0;
  double describe_ms = 0.0;  ///< median per fragment (the network on a stored cloud)
  double query_ms = 0.0;     ///< median of one query against timing_size stored descriptors (flat scan)
};

/// Throws InputError when no fragment has a true neighbour.
RetrievalResult run_retrieval_benchmark(const place::TrainingSet& fragments,
                                        const place::DescriptorModel& model, const RetrievalConfig& config,
                                        const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace fdslam::eval
