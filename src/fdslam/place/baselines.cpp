#include "fdslam/place/baselines.hpp"

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Feature.h>

#include "fdslam/core/error.hpp"
#include "fdslam/core/rgbd_frame.hpp"

namespace fdslam::place {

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

Keypoints3d FpfhMethod::describe(const RgbdView& view) const {
  open3d::geometry::PointCloud dense;
  const cv::Mat& d = view.depth;
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u) {
      const float z = d.at<float>(v, u);
      if (z > 0.0f && z <= config_.max_depth) dense.points_.push_back(view.camera.unproject(u, v, z));
    }
  Keypoints3d k;
  if (dense.points_.empty()) {
    k.descriptors.create(0, 33, CV_32FC1);
    return k;
  }
  const auto cloud = dense.VoxelDownSample(config_.voxel);
  cloud->EstimateNormals(open3d::geometry::KDTreeSearchParamHybrid(config_.normal_radius, 30));
  cloud->OrientNormalsTowardsCameraLocation(Eigen::Vector3d::Zero());
  const auto fpfh = open3d::pipelines::registration::ComputeFPFHFeature(
      *cloud, open3d::geometry::KDTreeSearchParamHybrid(config_.feature_radius, 100));
  const int n = static_cast<int>(cloud->points_.size());
  k.points = cloud->points_;
  k.descriptors.create(n, static_cast<int>(fpfh->Dimension()), CV_32FC1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k.descriptors.cols; ++j) k.descriptors.at<float>(i, j) = float(fpfh->data_(j, i));
  return k;
}

}  // namespace fdslam::place
