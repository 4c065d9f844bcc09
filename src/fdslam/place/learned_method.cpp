#include "fdslam/place/learned_method.hpp"

#include <opencv2/core/eigen.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/map/tsdf_volume.hpp"

namespace fdslam::place {

registration::Keypoints3d LearnedMethod::describe(const registration::RgbdView& view) const {
  if (view.depth.type() != CV_32FC1 || view.depth.cols != view.camera.width ||
      view.depth.rows != view.camera.height)
    throw InputError("learned: the depth image must be CV_32FC1 of the camera's size");
  map::TsdfVolume volume(tsdf_);
  volume.integrate(view.depth, view.colour, view.camera, Pose::Identity());
  const CloudExtraction e = extract_cloud(volume, cloud_);
  registration::Keypoints3d k;
  if (e.status != CloudStatus::Ok || e.cloud.size() < std::size_t(model_.config().k_local)) return k;
  const CloudDescriptors d = model_.describe(e.cloud, every_point_);
  k = keypoints_of(d);
  if (every_point_) {
    for (const Vec3f& p : e.cloud.points) k.every_point.push_back(p.cast<double>());
    cv::eigen2cv(d.every_local, k.every_descriptor);
  }
  return k;
}

registration::Keypoints3d keypoints_of(const CloudDescriptors& d) {
  registration::Keypoints3d k;
  for (const Vec3f& p : d.keypoints) k.points.push_back(p.cast<double>());
  cv::eigen2cv(d.local, k.descriptors);
  return k;
}

std::string default_model_path() {
  return FDSLAM_MODEL_DIR "/place_descriptors.pt";
}

}  // namespace fdslam::place
