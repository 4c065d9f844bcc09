#pragma once
// Run-time choice of the CPU fast paths of the kernels (map/integrate_simd, map/raycast_simd, the tracker's
// row loop in odometry/linearize). The build stays portable: those files compile their AVX2 code per function
// (target("avx2")), never with -march flags.
#if defined(__x86_64__) && defined(__GNUC__)
#define FDSLAM_HAVE_AVX2_KERNEL 1  ///< this compiler and platform build the AVX2 kernels
#endif

namespace fdslam {

/// True when the AVX2 fast paths are built and this CPU runs them (checked once; thread-safe).
bool cpu_has_avx2();

}  // namespace fdslam
