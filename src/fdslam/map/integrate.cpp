// TsdfVolume::integrate: parallel block allocation (per-thread key lists, deduplicated by a small
// direct-mapped cache, inserted serially), then a parallel per-block projective update.
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/map/integrate_kernels.hpp"
#include "fdslam/map/integrate_simd.hpp"
#include "fdslam/map/key_collector.hpp"
#include "fdslam/map/tsdf_volume.hpp"

namespace fdslam::map {

namespace {

/// Pixel cells of the allocation pass (power of two; split down to single pixels at depth edges).
constexpr int kAllocCell = 8;

void check_inputs(const cv::Mat& depth, const cv::Mat& colour, const PinholeCamera& camera, const Pose& T) {
  camera.validate("TsdfVolume::integrate camera");
  if (depth.type() != CV_32FC1)
    throw InputError("TsdfVolume::integrate: depth must be CV_32FC1 (metres), got type " +
                     std::to_string(depth.type()));
  if (depth.cols != camera.width || depth.rows != camera.height)
    throw InputError("TsdfVolume::integrate: depth is " + std::to_string(depth.cols) + "x" +
                     std::to_string(depth.rows) + " but the camera is " + std::to_string(camera.width) + "x" +
                     std::to_string(camera.height));
  if (!colour.empty() && (colour.type() != CV_8UC3 || colour.size() != depth.size()))
    throw InputError("TsdfVolume::integrate: colour must be empty or CV_8UC3 of the depth's size");
  if (!is_finite(T)) throw InputError("TsdfVolume::integrate: T_volume_camera is not finite");
}

FrameView frame_view(const cv::Mat& depth, const cv::Mat& colour) {
  FrameView f;
  f.depth = depth.ptr<float>();
  f.depth_stride = static_cast<int>(depth.step1());
  if (!colour.empty()) {
    f.rgb = colour.ptr<std::uint8_t>();
    f.rgb_stride = static_cast<int>(colour.step);
  }
  return f;
}

}  // namespace

void TsdfVolume::integrate(const RgbdFrame& frame, const PinholeCamera& camera, const Pose& T_volume_camera) {
  integrate(frame.depth, frame.colour, camera, T_volume_camera);
}

void TsdfVolume::integrate(const cv::Mat& depth, const cv::Mat& colour, const PinholeCamera& camera,
                           const Pose& T_volume_camera) {
  check_inputs(depth, colour, camera, T_volume_camera);
  const double reach = (config_.max_depth + config_.truncation) * 2.0;  // camera-to-voxel distance bound
  const double limit = (kKeyOffset - 2.0) * kBlockSize * config_.voxel_size - reach;
  if (T_volume_camera.translation().cwiseAbs().maxCoeff() > limit)
    throw InputError("TsdfVolume::integrate: camera centre is outside the addressable volume");
  const FrameView f = frame_view(depth, colour);

  AllocateParams ap;
  ap.T_volume_camera = to_rigid_f(T_volume_camera);
  ap.camera = to_camera_f(camera);
  ap.inv_voxel_size = 1.0f / voxel_size();
  ap.truncation = truncation();
  ap.min_depth = static_cast<float>(config_.min_depth);
  ap.max_depth = static_cast<float>(config_.max_depth);
  ap.split_depth = truncation();
  tbb::enumerable_thread_specific<KeyCollector> collectors;
  const int cells_x = (camera.width + kAllocCell - 1) / kAllocCell;
  const int cells_y = (camera.height + kAllocCell - 1) / kAllocCell;
  tbb::parallel_for(tbb::blocked_range<int>(0, cells_y), [&](const tbb::blocked_range<int>& rows) {
    KeyCollector& emit = collectors.local();
    for (int cy = rows.begin(); cy < rows.end(); ++cy)
      for (int cx = 0; cx < cells_x; ++cx)
        allocate_cell(ap, f, cx * kAllocCell, cy * kAllocCell, kAllocCell, emit);
  });
  std::vector<std::vector<BlockKey>> keys;
  for (auto& c : collectors) keys.push_back(std::move(c.keys));

  IntegrateParams ip;
  ip.T_camera_volume = to_rigid_f(T_volume_camera.inverse());
  ip.camera = ap.camera;
  ip.voxel_size = voxel_size();
  ip.truncation = truncation();
  ip.min_depth = ap.min_depth;
  ip.max_depth = ap.max_depth;
  ip.max_weight = static_cast<float>(config_.max_weight) * kWeightScale;
  ip.weight_power = config_.depth_weight_power;
  ip.weight_near = static_cast<float>(config_.depth_weight_near);
  const auto update = uses_avx2() ? integrate_block_avx2 : integrate_block;
  write_blocks(
      keys,
      [&](VoxelBlock& block, const Eigen::Vector3i& b, std::size_t) {
        update(block, b.x(), b.y(), b.z(), ip, f);
      },
      8);
}

}  // namespace fdslam::map
