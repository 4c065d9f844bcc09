#include "open3d_tsdf.hpp"

#include <string>
#include <vector>

#include <open3d/Open3D.h>

namespace fdslam::bench {
namespace o3c = open3d::core;
namespace o3g = open3d::t::geometry;

namespace {

o3c::Tensor intrinsic_tensor(const PinholeCamera& c) {
  return o3c::Tensor::Init<double>({{c.fx, 0, c.cx}, {0, c.fy, c.cy}, {0, 0, 1}});
}

o3c::Tensor extrinsic_tensor(const Pose& T_world_camera) {
  const Mat4 T = T_world_camera.inverse().matrix();  // Open3D's extrinsic maps world to camera
  o3c::Tensor out({4, 4}, o3c::Float64);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[r][c] = T(r, c);
  return out;
}

template <class T>
o3g::Image to_image(const cv::Mat& m, o3c::Dtype dtype) {
  const auto channels = static_cast<int64_t>(m.channels());
  o3c::Tensor t(m.ptr<T>(), {m.rows, m.cols, channels}, dtype);  // copies
  return o3g::Image(t);
}

}  // namespace

struct Open3dTsdf::Impl {
  o3g::VoxelBlockGrid grid;
  float truncation_voxels, max_depth;
  o3c::Tensor last_blocks;
};

Open3dTsdf::Open3dTsdf(double voxel_size, double truncation_voxels, double max_depth, int block_resolution)
    : impl_(
          new Impl{o3g::VoxelBlockGrid({"tsdf", "weight", "color"}, {o3c::Float32, o3c::UInt16, o3c::UInt16},
                                       {{1}, {1}, {3}}, static_cast<float>(voxel_size), block_resolution,
                                       40000, o3c::Device("CPU:0")),
                   static_cast<float>(truncation_voxels),
                   static_cast<float>(max_depth),
                   {}}) {
  // Open3D warns on every 320x240 ray-cast that its range map needed more fragments, then reallocates them:
  // harmless, but it buries the benchmark's figures.
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
}

Open3dTsdf::~Open3dTsdf() = default;

void Open3dTsdf::integrate(const cv::Mat& depth_mm, const cv::Mat& rgb, const PinholeCamera& camera,
                           const Pose& T_world_camera) {
  const auto depth = to_image<std::uint16_t>(depth_mm, o3c::UInt16);
  const auto colour = to_image<std::uint8_t>(rgb, o3c::UInt8);
  const auto K = intrinsic_tensor(camera), E = extrinsic_tensor(T_world_camera);
  impl_->last_blocks =
      impl_->grid.GetUniqueBlockCoordinates(depth, K, E, 1000.0f, impl_->max_depth, impl_->truncation_voxels);
  impl_->grid.Integrate(impl_->last_blocks, depth, colour, K, E, 1000.0f, impl_->max_depth,
                        impl_->truncation_voxels);
}

void Open3dTsdf::raycast(const PinholeCamera& camera, const Pose& T_world_camera, Outputs outputs) {
  const std::vector<std::string> attributes = outputs == Outputs::DepthColour
                                                  ? std::vector<std::string>{"depth", "color"}
                                                  : std::vector<std::string>{"vertex", "normal", "color"};
  impl_->grid.RayCast(impl_->last_blocks, intrinsic_tensor(camera), extrinsic_tensor(T_world_camera),
                      camera.width, camera.height, attributes, 1000.0f, 0.1f, impl_->max_depth, 3.0f,
                      impl_->truncation_voxels);
}

long Open3dTsdf::num_blocks() const {
  return static_cast<long>(impl_->grid.GetHashMap().Size());
}

}  // namespace fdslam::bench
