#include "fdslam/registration/orb_method.hpp"

#include "fdslam/core/error.hpp"
#include "fdslam/core/rgbd_frame.hpp"

namespace fdslam::registration {

Keypoints3d OrbMethod::describe(const RgbdView& view) const {
  if (view.depth.type() != CV_32FC1 || view.depth.cols != view.camera.width ||
      view.depth.rows != view.camera.height)
    throw InputError("orb: the depth image must be CV_32FC1 of the camera's size");
  const features::KeyframeFeatures f =
      features::extract_features(view.colour, points_from_depth(view.depth, view.camera), config_);
  Keypoints3d k;
  std::vector<int> rows;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f.has_depth(i)) {
      k.points.push_back(f.p_camera[i]);
      rows.push_back(static_cast<int>(i));
    }
  k.descriptors.create(static_cast<int>(rows.size()), f.descriptors.cols, CV_8UC1);
  for (std::size_t r = 0; r < rows.size(); ++r) f.descriptors.row(rows[r]).copyTo(k.descriptors.row(int(r)));
  return k;
}

}  // namespace fdslam::registration
