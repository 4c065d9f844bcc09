#pragma once
// The FPFH relocalisation baseline (Rusu et al. 2009, Open3D's implementation) on the depth image's point
// cloud. Its own library, so that only what compares against it (the relocalisation benchmark) links
// Open3D.
#include "fdslam/registration/keypoints.hpp"

namespace fdslam::registration {

struct FpfhConfig {
  double voxel = 0.05;           ///< m; the depth cloud is voxel-downsampled to this, every point a keypoint
  double normal_radius = 0.10;   ///< m; normals from neighbours within this (at most 30)
  double feature_radius = 0.25;  ///< m; FPFH histograms over neighbours within this (at most 100)
  double max_depth = 4.0;        ///< m; farther depth is ignored (its noise exceeds the voxel)
};

/// FPFH descriptors (33 bins) of the voxel-downsampled depth cloud, normals oriented toward the camera.
class FpfhMethod : public KeypointMethod {
 public:
  explicit FpfhMethod(const FpfhConfig& config = {}) : config_(config) {}
  std::string name() const override { return "fpfh"; }
  Keypoints3d describe(const RgbdView& view) const override;

 private:
  FpfhConfig config_;
};

}  // namespace fdslam::registration
