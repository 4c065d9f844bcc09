#pragma once
// A voxel-block-hashed TSDF volume (Niessner et al. 2013, "Real-time 3D reconstruction at scale using voxel
// hashing"): 8^3-voxel blocks allocated where surfaces are seen, found through an open-addressing hash of
// block coordinates. Integration and ray-casting follow KinectFusion (Newcombe et al. 2011).
//
// Frames: the volume has its own frame ("volume", e.g. a sub-map's); a camera's pose in it is
// T_volume_camera (p_volume = T_volume_camera * p_camera). Voxel g (integer) has its centre at
// p_volume = g * voxel_size.
//
// Thread-safety: const members (raycast, sample, extract_*, memory queries) may run concurrently with each
// other; integrate, clear and fuse_into (on the target) modify the volume and must not run concurrently with
// anything else on the same volume. Each call parallelises internally with TBB.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/kernel_conversions.hpp"
#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/core/surface_image.hpp"
#include "fdslam/core/triangle_mesh.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/map/block_hash.hpp"
#include "fdslam/map/block_pool.hpp"
#include "fdslam/map/crossing_mask.hpp"
#include "fdslam/map/kernel_types.hpp"
#include "fdslam/map/tsdf_config.hpp"

namespace fdslam::map {

/// Trilinearly interpolated contents of the volume at one point.
struct VoxelSample {
  float tsdf = 0.0f;    ///< normalised TSDF in [-1, 1] (sdf / truncation)
  float sdf = 0.0f;     ///< the same in metres (tsdf * truncation)
  float weight = 0.0f;  ///< accumulated weight (observations, capped at max_weight)
  Eigen::Vector3f colour = Eigen::Vector3f::Zero();  ///< RGB in [0, 255]
};

class TsdfVolume {
 public:
  /// Bytes of one block: 512 voxels x 8 bytes. Per block the table (load <= 1/2), coordinates, flags,
  /// crossing mask (64 bytes) and chunk index add ~110-140 bytes more (memory_bytes() counts them).
  static constexpr std::size_t kBytesPerBlock = sizeof(VoxelBlock);

  /// Throws InputError when the config is invalid.
  explicit TsdfVolume(const TsdfConfig& config = {});

  /// Fuses a depth image (CV_32FC1, z-depth in metres, 0 = invalid) and an optional colour image (CV_8UC3 RGB
  /// of the same size, or empty) seen by `camera` at T_volume_camera: allocates the blocks within +-mu of the
  /// measured surface, then updates their voxels projectively. Work is proportional to the blocks the frame
  /// touches, not to the map. Throws InputError for images of the wrong type or size (vs camera), a
  /// non-finite pose or a camera centre outside the addressable volume (+-83 km at 1 cm).
  void integrate(const cv::Mat& depth, const cv::Mat& colour, const PinholeCamera& camera,
                 const Pose& T_volume_camera);
  /// The same for a frame (its depth and colour).
  void integrate(const RgbdFrame& frame, const PinholeCamera& camera, const Pose& T_volume_camera);

  /// Ray-casts the zero level set seen by `camera` at T_volume_camera: points and unit normals (toward the
  /// camera) in the camera frame, intensity = grey of the fused colour in [0, 1]; NaN where no surface.
  /// Throws InputError for an invalid camera or a non-finite pose.
  SurfaceImage raycast(const PinholeCamera& camera, const Pose& T_volume_camera) const;
  /// The same into `out`, reusing its buffers.
  void raycast(const PinholeCamera& camera, const Pose& T_volume_camera, SurfaceImage& out) const;

  /// Trilinear interpolation at p_volume (m); nullopt when any of the 8 surrounding voxels is unobserved.
  std::optional<VoxelSample> sample(const Vec3f& p_volume) const;

  /// Marching-cubes mesh of the zero level set (Lorensen & Cline 1987) with vertex colours and normals,
  /// continuous across blocks; vertices are shared between triangles (one per crossed voxel edge).
  TriangleMesh extract_mesh() const;
  /// The zero-crossings on voxel edges (the mesh's vertices) with interpolated colour and normal.
  TriangleMesh extract_point_cloud() const;

  std::size_t num_blocks() const { return pool_.size(); }
  /// Bytes held by blocks, table, coordinates and chunk index.
  std::size_t memory_bytes() const;
  const TsdfConfig& config() const { return config_; }
  /// True when integration and ray-casting run the AVX2 kernels: config().simd and a CPU that has AVX2.
  bool uses_avx2() const;
  float voxel_size() const { return static_cast<float>(config_.voxel_size); }
  float truncation() const { return static_cast<float>(config_.truncation); }
  /// Removes all blocks.
  void clear();

  /// A write of one block's voxels by write_blocks: the block, its block coordinates, and its position in
  /// the list write_blocks returns.
  using BlockWrite = std::function<void(VoxelBlock& block, const Eigen::Vector3i& coord, std::size_t i)>;
  /// The one door for writing voxels besides integrate() (global fusion, decoding a saved volume): finds or
  /// allocates the blocks with the given keys, calls `write` once on each distinct block, in parallel over
  /// the blocks (`grain` blocks a task), and then keeps has_surface and the crossing masks of the written
  /// blocks right. `write` must touch only the block it is given. Returns the pool indices of the distinct
  /// blocks in the order first seen (`write`'s i). Not thread-safe (see above).
  std::vector<std::int32_t> write_blocks(const std::vector<std::vector<BlockKey>>& keys,
                                         const BlockWrite& write, std::size_t grain = 8);

  /// Read-only access, for kernels, meshing and global fusion.
  VolumeView view() const;
  const BlockPool& pool() const { return pool_; }
  /// Index of block `coord`, or -1.
  std::int32_t find_block(const Eigen::Vector3i& coord) const;
  /// Blocks grouped by chunk (8^3 blocks), for culling whole chunks at once.
  const std::vector<std::vector<std::int32_t>>& chunks() const { return chunk_blocks_; }
  const Eigen::Vector3i& chunk_coord(std::size_t c) const { return chunk_coords_[c]; }
  /// Whether block i may hold a zero crossing (an observed voxel with tsdf <= 0); kept up to date by
  /// integrate and fuse_into, used to bound ray-casting.
  bool has_surface(std::int32_t i) const { return surface_[static_cast<std::size_t>(i)] != 0; }
  /// The voxels of block i within one voxel of which a zero crossing may be (see CrossingMask).
  const CrossingMask& crossing_mask(std::int32_t i) const { return crossing_[static_cast<std::size_t>(i)]; }

 private:
  std::int32_t find_or_add(BlockKey key);
  /// Finds or allocates the blocks with the given keys; returns the indices of the distinct blocks among
  /// them (each once), in the order first seen.
  std::vector<std::int32_t> allocate(const std::vector<std::vector<BlockKey>>& keys);
  /// Recomputes has_surface and the crossing masks of blocks[begin, end) (after writing them). Thread-safe
  /// for distinct blocks.
  void update_surface_flags(const std::vector<std::int32_t>& blocks, std::size_t begin, std::size_t end);

  TsdfConfig config_;
  BlockHash hash_;
  BlockPool pool_;
  std::vector<std::uint8_t> surface_;   ///< per block: has_surface
  std::vector<CrossingMask> crossing_;  ///< per block
  std::vector<std::uint32_t> stamp_;    ///< per block: the last allocate() call that returned it
  std::uint32_t epoch_ = 0;
  BlockHash chunk_hash_;
  std::vector<std::vector<std::int32_t>> chunk_blocks_;
  std::vector<Eigen::Vector3i> chunk_coords_;
};

/// Fuses `source` into `target` at T_target_source (global fusion of sub-maps): allocates the target blocks
/// that observed source voxels map into, then for each voxel of those blocks warps its centre into the
/// source (T_source_target), samples the source trilinearly (over its observed corners, renormalised, when
/// at least half the trilinear weight is observed) and fuses TSDF, weight and colour with the
/// weighted average (weights capped at target's max_weight). TSDF values are rescaled when the
/// truncations differ. Parallel over blocks. Throws InputError for a non-finite pose.
void fuse_into(TsdfVolume& target, const TsdfVolume& source, const Pose& T_target_source);

using kernels::to_camera_f;
using kernels::to_rigid_f;

}  // namespace fdslam::map
