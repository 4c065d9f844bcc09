#pragma once
// An AVX2 march of eight rays at once for x86-64 CPUs that have it, chosen at run time so the default build
// stays portable. Each lane runs exactly the loop of raycast_ray (raycast_kernels.hpp), bit for bit (the
// same IEEE operations in the same order, no FMA), through free, unobserved and unallocated space, up to the
// first observed voxel with tsdf <= 0; there it stops with its MarchState, and raycast_ray resumes it from
// that state (bracket, refinement), so a ray-cast with the packet march writes the very same image as one
// without. The gradient and colour at the eight crossings are then computed together as well. The scalar
// kernel stays the reference and the one other back-ends share.
#include "fdslam/core/cpu_features.hpp"
#include "fdslam/map/raycast_kernels.hpp"

namespace fdslam::map {

inline constexpr int kPacketLanes = 8;

/// Advances lane i from states[i] as raycast_ray's loop would, until it passes z_end[i] (resume[i] = false:
/// no crossing on this ray) or it reaches an observed voxel with tsdf <= 0 (resume[i] = true, states[i] is
/// where raycast_ray goes on). A lane may also stop early with resume[i] = true when few lanes are left
/// marching: the scalar loop finishes it from its state. `cache` is the calling thread's. Precondition:
/// cpu_has_avx2().
void march_packet_avx2(const VolumeView& vol, const RaycastParams& rp, const Ray rays[kPacketLanes],
                       const float z_end[kPacketLanes], BlockCache& cache, MarchState states[kPacketLanes],
                       bool resume[kPacketLanes]);

/// central_gradient_colour (sample_kernels.hpp) at q[i] for the lanes i in the bit mask `lanes`, bit for bit:
/// ok[i] where it succeeds, with gradient[i] and colour[i]; ok[i] = false elsewhere (the caller falls back to
/// sample_surface's cell gradient as the scalar kernel does). Precondition: cpu_has_avx2().
void surface_packet_avx2(const VolumeView& vol, const Float3 q[kPacketLanes], int lanes, BlockCache& cache,
                         Float3 gradient[kPacketLanes], Float3 colour[kPacketLanes], bool ok[kPacketLanes]);

}  // namespace fdslam::map
