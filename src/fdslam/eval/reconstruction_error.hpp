#pragma once
// Reconstruction error as ICL-NUIM reports it (Handa et al., ICRA 2014): points sampled on the
// reconstructed surface, their distance to the ground-truth surface; plus completeness.
#include <cstdint>

#include "fdslam/core/triangle_mesh.hpp"
#include "fdslam/eval/stats.hpp"

namespace fdslam::eval {

struct ReconstructionConfig {
  std::size_t samples = 200000;  ///< points sampled on each surface
  double completeness_threshold =
      0.02;  ///< m; a ground-truth sample within this of the reconstruction counts
  std::uint32_t seed = 1;
};

struct ReconstructionResult {
  ErrorStats accuracy;        ///< m; reconstruction samples -> ground-truth surface (ICL-NUIM's figure: mean)
  ErrorStats coverage;        ///< m; ground-truth samples -> reconstruction
  double completeness = 0.0;  ///< fraction of ground-truth samples within completeness_threshold
};

/// Throws InputError when either mesh is empty. A reconstruction without triangles is treated as a
/// point cloud.
ReconstructionResult evaluate_reconstruction(const TriangleMesh& reconstruction,
                                             const TriangleMesh& groundtruth,
                                             const ReconstructionConfig& config = {});

}  // namespace fdslam::eval
