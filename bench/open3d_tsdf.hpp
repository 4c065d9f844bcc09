#pragma once
// Open3D 0.16's t::geometry::VoxelBlockGrid (CPU) behind a two-call interface, for side-by-side timing.
#include <memory>

#include <opencv2/core.hpp>

#include "fdslam/core/camera.hpp"

namespace fdslam::bench {

class Open3dTsdf {
 public:
  /// The (tsdf float, weight uint16, colour uint16) layout is Open3D's own recommended SLAM setting;
  /// `block_resolution` voxels per block edge (Open3D's default is 16; fdslam's blocks are 8, which is also
  /// faster for Open3D on this machine); truncation is given in voxels as Open3D takes it.
  Open3dTsdf(double voxel_size, double truncation_voxels, double max_depth, int block_resolution);
  ~Open3dTsdf();
  /// depth_mm CV_16UC1, rgb CV_8UC3; T_world_camera as everywhere in fdslam.
  void integrate(const cv::Mat& depth_mm, const cv::Mat& rgb, const PinholeCamera& camera,
                 const Pose& T_world_camera);
  /// What a ray-cast renders. fdslam's ray-cast gives points, normals and colour (intensity), so the
  /// like-for-like comparison asks Open3D for vertex + normal + colour; depth + colour is what earlier
  /// benches timed (Open3D then skips its normals, ~a third of its ray-cast).
  enum class Outputs { DepthColour, VertexNormalColour };
  /// Ray-casts over the blocks of the last integrated frame (as Open3D's own examples do).
  void raycast(const PinholeCamera& camera, const Pose& T_world_camera, Outputs outputs);
  long num_blocks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fdslam::bench
