#pragma once
// The frame-pair relocalisation benchmark (`fdslam bench reloc`): the protocol of reloc_protocol.hpp run over
// a data set with ground truth, for several keypoint methods and their combinations.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fdslam/eval/reloc_protocol.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/place_eval/place_config.hpp"

namespace fdslam::eval {

/// A benchmarked method: its name and the keypoint kinds whose correspondences one RANSAC pools (one kind
/// for a plain method, several for a combined one). The methods are not owned.
struct RelocMethod {
  std::string name;
  std::vector<const registration::KeypointMethod*> parts;
};

struct RelocBenchmarkResult {
  std::size_t frames_with_pose = 0;
  std::vector<std::size_t> selected;  ///< frame indices
  std::vector<FramePair> pairs;
  std::map<std::string, MethodSummary> summaries;  ///< per method
};

/// Called as work progresses: a stage name ("pairs", "describe", "register"), items done and in all.
using ProgressFn = std::function<void(const std::string& stage, std::size_t done, std::size_t total)>;

/// Selects frames, draws co-visible pairs, describes each paired frame once per keypoint kind (timed),
/// registers every pair with every method (same matcher and RANSAC for all) and scores it. A pair's time
/// is the description of both frames by the method's kinds, the matching and the RANSAC. Throws InputError
/// when the data set has fewer than two frames with ground truth.
RelocBenchmarkResult run_reloc_benchmark(const io::Dataset& dataset, const std::vector<RelocMethod>& methods,
                                         const eval::PlaceConfig& place, const RelocProtocol& protocol,
                                         const ProgressFn& progress = {});

}  // namespace fdslam::eval
