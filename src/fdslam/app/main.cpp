#include <malloc.h>

#include <iostream>

#include "fdslam/app/command.hpp"

int main(int argc, char** argv) {
  // Per-frame images (1.2 MB float maps) are above glibc's default mmap threshold, so each allocation would
  // be a fresh mmap whose pages fault in zeroed; glibc raises the threshold only after some frees, so runs
  // differed by chance. Measured on RedKitchen (400 frames, 2 cores): 50.3 ms/frame without, 40.5 ms with
  // (pyramid 8.6 -> 3.1 ms, tracking 11.2 -> 9.2 ms). Freed memory is then kept for reuse.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  return fdslam::app::run_cli(argc, argv, std::cout, std::cerr);
}
