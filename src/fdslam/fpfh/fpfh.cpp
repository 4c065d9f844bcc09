#include "fdslam/fpfh/fpfh.hpp"

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Feature.h>

namespace fdslam::registration {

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

}  // namespace fdslam::registration
