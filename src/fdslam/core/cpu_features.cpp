#include "fdslam/core/cpu_features.hpp"

namespace fdslam {

bool cpu_has_avx2() {
#ifdef FDSLAM_HAVE_AVX2_KERNEL
  static const bool available = __builtin_cpu_supports("avx2");
  return available;
#else
  return false;
#endif
}

}  // namespace fdslam
