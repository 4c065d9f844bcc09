#pragma once
// The ORB keypoint method: ORB on the colour image (features::extract_features), each keypoint with its
// point from depth. The front-end's feature check, relocalisation and the relocalisation benchmark use it.
#include "fdslam/features/orb_features.hpp"
#include "fdslam/registration/keypoints.hpp"

namespace fdslam::registration {

/// ORB keypoints (features::extract_features) that have a reliable depth.
class OrbMethod : public KeypointMethod {
 public:
  explicit OrbMethod(const features::OrbConfig& config = {}) : config_(config) {}
  std::string name() const override { return "orb"; }
  /// Throws InputError when the depth image is not CV_32FC1 of the camera's size.
  Keypoints3d describe(const RgbdView& view) const override;

 private:
  features::OrbConfig config_;
};

}  // namespace fdslam::registration
