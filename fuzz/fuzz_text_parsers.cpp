// libFuzzer target for the text parsers of the io module. Expected behaviour for any input: a result or
// fdslam::InputError. Anything else (a crash, a sanitizer report, another exception, a hang, a result that
// breaks the parser's documented guarantees) is a bug.
//
// Build: CXX=clang++ cmake -S . -B build-fuzz -DFDSLAM_BUILD_FUZZERS=ON -DFDSLAM_BUILD_TESTS=OFF
//        cmake --build build-fuzz --target fuzz_text_parsers
// Run:   build-fuzz/fuzz/fuzz_text_parsers -max_total_time=180 fuzz/corpus
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "fdslam/core/error.hpp"
#include "fdslam/io/association.hpp"
#include "fdslam/io/frame_selection.hpp"
#include "fdslam/io/matrix_text.hpp"
#include "fdslam/io/scannet_dataset.hpp"
#include "fdslam/io/seven_scenes_dataset.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/io/tum_dataset.hpp"

namespace {

using fdslam::InputError;

void check(bool ok) {
  if (!ok) std::abort();  // a documented guarantee does not hold: let libFuzzer report the input
}

template <typename F>
void expect_result_or_input_error(F&& parse) {
  try {
    parse();
  } catch (const InputError&) {
  }
  // Any other exception escapes and libFuzzer reports it as a crash.
}

bool is_rotation(const fdslam::Mat3& R) {
  return R.allFinite() && (R.transpose() * R - fdslam::Mat3::Identity()).norm() < 1e-9 &&
         R.determinant() > 0.0;
}

/// associate.py on values, O(n*m), as reference for associate_timestamps (small inputs only).
std::vector<std::pair<double, double>> associate_reference(const std::vector<double>& first,
                                                           const std::vector<double>& second,
                                                           double max_difference) {
  std::vector<std::tuple<double, double, double>> potential;
  for (double a : first)
    for (double b : second)
      if (std::abs(a - b) < max_difference) potential.emplace_back(std::abs(a - b), a, b);
  std::sort(potential.begin(), potential.end());
  std::set<double> free_a(first.begin(), first.end()), free_b(second.begin(), second.end());
  std::vector<std::pair<double, double>> matches;
  for (const auto& [d, a, b] : potential)
    if (free_a.erase(a) && free_b.erase(b)) matches.emplace_back(a, b);
  std::sort(matches.begin(), matches.end());
  return matches;
}

void fuzz_command_line_values(const std::string& text);

/// Differential check of the fast association on the timestamps of two parsed lists.
void check_association(const std::vector<double>& first, const std::vector<double>& second) {
  if (first.size() * second.size() > 20000) return;
  for (double max_difference : {0.02, 0.5, 1e300}) {
    const auto fast = fdslam::io::associate_timestamps(first, second, max_difference);
    std::vector<std::pair<double, double>> values;
    for (const auto& [i, j] : fast) {
      check(i < first.size() && j < second.size());
      values.emplace_back(first[i], second[j]);
    }
    check(values == associate_reference(first, second, max_difference));
  }
}

std::vector<double> tum_list_stamps(const std::string& text) {
  std::vector<double> stamps;
  expect_result_or_input_error([&] {
    const auto list = fdslam::io::parse_tum_file_list(text, "fuzz.txt");
    check(!list.empty());
    for (std::size_t k = 0; k < list.size(); ++k) {
      check(std::isfinite(list[k].timestamp) && !list[k].path.empty());
      check(k == 0 || list[k].timestamp > list[k - 1].timestamp);
      stamps.push_back(list[k].timestamp);
    }
  });
  return stamps;
}

std::vector<double> trajectory_stamps(const std::string& text) {
  std::vector<double> stamps;
  expect_result_or_input_error([&] {
    const auto poses = fdslam::io::parse_tum_trajectory(text, "fuzz.txt");
    check(!poses.empty());
    for (std::size_t k = 0; k < poses.size(); ++k) {
      check(std::isfinite(poses[k].timestamp) && poses[k].T_world_camera.translation().allFinite());
      check(is_rotation(poses[k].T_world_camera.linear()));
      check(k == 0 || poses[k].timestamp > poses[k - 1].timestamp);
      stamps.push_back(poses[k].timestamp);
    }
  });
  return stamps;
}

void fuzz_other_parsers(const std::string& text) {
  expect_result_or_input_error([&] {
    const auto list = fdslam::io::parse_associations(text, "fuzz.txt");
    for (std::size_t k = 1; k < list.size(); ++k)
      check(list[k].colour_timestamp > list[k - 1].colour_timestamp);
  });
  expect_result_or_input_error([&] {
    const fdslam::Pose T = fdslam::io::parse_seven_scenes_pose(text, "fuzz.txt");
    check(is_rotation(T.linear()) && T.translation().allFinite());
  });
  expect_result_or_input_error([&] {
    const auto T = fdslam::io::parse_scannet_pose(text, "fuzz.txt");
    if (T) check(is_rotation(T->linear()) && T->translation().allFinite());
  });
  expect_result_or_input_error([&] {
    const auto cam = fdslam::io::parse_camera_file(text, "fuzz.txt");
    check(cam.fx > 0.0 && cam.fy > 0.0);
  });
  expect_result_or_input_error([&] {
    const auto M = fdslam::io::parse_matrix(text, "fuzz.txt", 3, 3);
    fdslam::io::camera_from_matrix(M, "fuzz.txt");
  });
  fuzz_command_line_values(text);
}

/// The parsers behind command-line values: a number (--stride, --max-map-memory, ... through the CLI's
/// validators) and --frames ranges.
void fuzz_command_line_values(const std::string& text) {
  double value = 0.0;
  if (fdslam::io::parse_double(text, value)) {
    char* end = nullptr;
    const double reference = std::strtod(text.c_str(), &end);  // the whole field, as strtod reads it
    check(!text.empty() && end == text.c_str() + text.size() && (value == reference || std::isnan(value)));
  }
  for (const std::size_t size : {std::size_t{0}, std::size_t{1}, std::size_t{1000}}) {
    for (const std::size_t stride : {std::size_t{1}, std::size_t{7}}) {
      expect_result_or_input_error([&] {
        const auto frames = fdslam::io::select_frames({text, stride, 0}, size);
        check(!frames.empty() && std::is_sorted(frames.begin(), frames.end()) && frames.back() < size);
        check(std::adjacent_find(frames.begin(), frames.end()) == frames.end());
      });
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto list = tum_list_stamps(text);
  const auto trajectory = trajectory_stamps(text);
  check_association(list, trajectory);
  check_association(list, list);
  // A UTF-8 byte-order mark in front changes nothing once read_text_file strips it.
  const std::string with_bom = "\xEF\xBB\xBF" + text;
  check(fdslam::io::strip_utf8_bom(with_bom) == text);
  check(tum_list_stamps(fdslam::io::strip_utf8_bom(with_bom)) == list);
  fuzz_other_parsers(text);
  return 0;
}
