#include "fdslam/io/frame_selection.hpp"

#include <charconv>
#include <string_view>

#include "fdslam/core/error.hpp"

namespace fdslam::io {

namespace {

bool parse_index(std::string_view text, std::size_t& out) {
  if (text.empty()) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc() && end == text.data() + text.size();
}

struct Range {
  std::size_t begin = 0, end = 0;
};

Range parse_range(std::string_view text, std::size_t size) {
  const std::string what = "--frames range '" + std::string(text) + "'";
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos)
    throw InputError(what + ": expected BEGIN:END (half-open frame indices, END may be left out)");
  Range r;
  const std::string_view end_text = text.substr(colon + 1);
  if (!parse_index(text.substr(0, colon), r.begin) || (!end_text.empty() && !parse_index(end_text, r.end)))
    throw InputError(what + ": BEGIN and END must be non-negative whole numbers");
  if (end_text.empty()) r.end = size;
  if (r.begin >= size)
    throw InputError(what + ": starts at or past the data set's last frame (it has " + std::to_string(size) +
                     " frames)");
  if (r.end > size) throw InputError(what + ": ends past the data set's " + std::to_string(size) + " frames");
  if (r.end <= r.begin) throw InputError(what + ": is empty (END must be greater than BEGIN)");
  return r;
}

std::vector<Range> parse_ranges(const std::string& ranges, std::size_t size) {
  std::vector<Range> out;
  if (ranges.empty()) return {{0, size}};
  std::string_view rest(ranges);
  for (;;) {
    const std::size_t comma = rest.find(',');
    const Range r = parse_range(rest.substr(0, comma), size);
    if (!out.empty() && r.begin < out.back().end)
      throw InputError("--frames '" + ranges + "': ranges must be in order and must not overlap");
    out.push_back(r);
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return out;
}

}  // namespace

std::vector<std::size_t> select_frames(const FrameSelection& selection, std::size_t size) {
  if (selection.stride == 0) throw InputError("--stride must be at least 1");
  if (size == 0) throw InputError("the data set has no frame to select");
  std::vector<std::size_t> out;
  std::size_t counted = 0;
  for (const Range& r : parse_ranges(selection.ranges, size))
    for (std::size_t i = r.begin; i < r.end; ++i, ++counted)
      if (counted % selection.stride == 0) out.push_back(i);
  if (selection.max_frames > 0 && out.size() > selection.max_frames) out.resize(selection.max_frames);
  return out;
}

}  // namespace fdslam::io
