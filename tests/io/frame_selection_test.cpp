// io/frame_selection: ranges, stride and limit, and the messages for bad selections.
#include <gtest/gtest.h>

#include "fdslam/io/frame_selection.hpp"
#include "io_test_util.hpp"

namespace fdslam::io {
namespace {

std::vector<std::size_t> v(std::initializer_list<std::size_t> l) {
  return l;
}

TEST(FrameSelection, RangesStrideAndLimit) {
  EXPECT_EQ(select_frames({}, 4), v({0, 1, 2, 3}));
  EXPECT_EQ(select_frames({"0:2,5:7", 1, 0}, 10), v({0, 1, 5, 6}));
  EXPECT_EQ(select_frames({"8:", 1, 0}, 10), v({8, 9}));
  EXPECT_EQ(select_frames({"", 3, 0}, 10), v({0, 3, 6, 9}));
  // The stride counts across the ranges: the jump does not restart it.
  EXPECT_EQ(select_frames({"0:4,6:10", 3, 0}, 10), v({0, 3, 8}));
  EXPECT_EQ(select_frames({"", 2, 3}, 10), v({0, 2, 4}));
}

TEST(FrameSelection, NamesWhatIsWrong) {
  EXPECT_INPUT_ERROR(select_frames({"5", 1, 0}, 10), "'5': expected BEGIN:END");
  EXPECT_INPUT_ERROR(select_frames({"a:4", 1, 0}, 10), "'a:4': BEGIN and END must be");
  EXPECT_INPUT_ERROR(select_frames({"-1:4", 1, 0}, 10), "'-1:4'");
  EXPECT_INPUT_ERROR(select_frames({"4:4", 1, 0}, 10), "'4:4': is empty");
  EXPECT_INPUT_ERROR(select_frames({"0:11", 1, 0}, 10), "ends past the data set's 10 frames");
  EXPECT_INPUT_ERROR(select_frames({"10:", 1, 0}, 10), "starts at or past");
  EXPECT_INPUT_ERROR(select_frames({"5:8,0:2", 1, 0}, 10), "in order and must not overlap");
  EXPECT_INPUT_ERROR(select_frames({"0:5,4:8", 1, 0}, 10), "in order and must not overlap");
  EXPECT_INPUT_ERROR(select_frames({"0:5,", 1, 0}, 10), "''");
  EXPECT_INPUT_ERROR(select_frames({"", 0, 0}, 10), "--stride must be at least 1");
}

}  // namespace
}  // namespace fdslam::io
