#pragma once
// Which frames of a data set a run processes: half-open index ranges and a stride, so that a user can make a
// kidnapped camera (a jump between ranges, e.g. "0:400,650:1000") or a fast camera (a large stride) from
// any data set.
#include <cstddef>
#include <string>
#include <vector>

namespace fdslam::io {

struct FrameSelection {
  std::string ranges;      ///< "a:b,c:d" half-open frame index ranges in order; "a:" runs to the end; "": all
  std::size_t stride = 1;  ///< keep every stride-th frame of the ranges (counted across them)
  std::size_t max_frames = 0;  ///< at most this many frames after the stride (0: no limit)
};

/// The data-set indices selected out of `size` frames, ascending. Throws InputError naming the range for
/// a malformed, empty, overlapping, unordered or out-of-range range, a zero stride, or a selection of no
/// frame.
std::vector<std::size_t> select_frames(const FrameSelection& selection, std::size_t size);

}  // namespace fdslam::io
