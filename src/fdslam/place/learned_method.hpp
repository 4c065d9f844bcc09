#pragma once
// The learned relocalisation method: a view fused into a small TSDF volume, its cloud (point_cloud.hpp)
// described by the descriptor network, and the keypoints' local descriptors matched like any other kind.
#include <string>

#include "fdslam/map/tsdf_config.hpp"
#include "fdslam/place/descriptor_model.hpp"
#include "fdslam/registration/keypoints.hpp"
#include "fdslam/place/point_cloud.hpp"

namespace fdslam::place {

/// Keypoints of the network's NMS (at most NetConfig::keypoints) with their 128-d float descriptors, in the
/// view's camera frame. A view whose cloud is too small gives no keypoints. Thread-safe (describe is
/// const); the model is not owned and must outlive the method.
class LearnedMethod : public registration::KeypointMethod {
 public:
  /// `every_point`: also give every cloud point with its descriptor (Keypoints3d::every_point), for
  /// MatchConfig::against_every_point.
  LearnedMethod(const DescriptorModel& model, const map::TsdfConfig& tsdf, const CloudConfig& cloud,
                bool every_point = false)
      : model_(model), tsdf_(tsdf), cloud_(cloud), every_point_(every_point) {}
  std::string name() const override { return "learned"; }
  registration::Keypoints3d describe(const registration::RgbdView& view) const override;

 private:
  const DescriptorModel& model_;
  map::TsdfConfig tsdf_;
  CloudConfig cloud_;
  bool every_point_;
};

/// The descriptors' keypoints as 3-D keypoints with CV_32F descriptor rows (matched like any other kind).
registration::Keypoints3d keypoints_of(const CloudDescriptors& d);

/// The model file fdslam uses when none is given: the one shipped in the source tree's models/ folder.
std::string default_model_path();

}  // namespace fdslam::place
