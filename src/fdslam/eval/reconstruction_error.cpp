#include "fdslam/eval/reconstruction_error.hpp"

#include <algorithm>

#include "fdslam/core/error.hpp"
#include "fdslam/eval/surface_distance.hpp"

namespace fdslam::eval {

ReconstructionResult evaluate_reconstruction(const TriangleMesh& reconstruction,
                                             const TriangleMesh& groundtruth,
                                             const ReconstructionConfig& config) {
  if (reconstruction.vertices.empty()) throw InputError("reconstruction error: the reconstruction is empty");
  if (groundtruth.vertices.empty() || groundtruth.triangles.empty())
    throw InputError("reconstruction error: the ground-truth mesh has no triangles");
  ReconstructionResult result;
  {
    const SurfaceDistance to_groundtruth(groundtruth);
    const auto samples = sample_surface(reconstruction, config.samples, config.seed);
    result.accuracy = compute_stats(to_groundtruth.distances(samples.points));
  }
  const SurfaceDistance to_reconstruction(reconstruction);
  const auto samples = sample_surface(groundtruth, config.samples, config.seed + 1);
  const auto distances = to_reconstruction.distances(samples.points);
  const auto within = std::count_if(distances.begin(), distances.end(),
                                    [&](double d) { return d <= config.completeness_threshold; });
  result.completeness = static_cast<double>(within) / static_cast<double>(distances.size());
  result.coverage = compute_stats(distances);
  return result;
}

}  // namespace fdslam::eval
