// Times the dense tracker frame to frame on real sequences (frame pyramid and track(), each the fastest of
// REPEATS runs per frame), with 2 TBB threads and with 1, and prints its relative-pose errors against the
// ground truth.
//   bench_frame_to_frame [FOLDER...] [--frames 201] [--repeats 3]
// Default folders: RedKitchen and fr1/rpy under FDSLAM_DATA_DIR (those that exist), read as `fdslam run`
// reads them (camera preset auto).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <CLI/CLI.hpp>

#include "fdslam/core/error.hpp"
#include "frame_to_frame.hpp"

int main(int argc, char** argv) {
  using namespace fdslam;
  CLI::App app{"Times frame-to-frame dense tracking on real sequences, with 2 threads and with 1"};
  std::vector<std::string> folders;
  std::size_t frames = 201;
  int repeats = 3;
  app.add_option("FOLDER", folders,
                 "Data sets with ground truth (default: 7scenes_redkitchen and tum_fr1_rpy under "
                 "FDSLAM_DATA_DIR)");
  app.add_option("--frames", frames, "Frames per sequence, the first against none (default 201)")
      ->check(CLI::Range(std::size_t{2}, std::size_t{1} << 30));
  app.add_option("--repeats", repeats, "Timed runs per frame, the fastest kept (default 3)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  if (folders.empty())
    for (const char* name : {"7scenes_redkitchen", "tum_fr1_rpy"}) {
      const std::string f = std::string(FDSLAM_DATA_DIR) + "/" + name;
      if (std::filesystem::is_directory(f))
        folders.push_back(f);
      else
        std::printf("skipping %s: %s not found\n", name, f.c_str());
    }
  if (folders.empty()) {
    std::fprintf(stderr, "error: no data set to run (give FOLDER or set up %s)\n", FDSLAM_DATA_DIR);
    return 2;
  }
  try {
    for (const std::string& folder : folders) {
      const auto data = io::open_dataset(folder);
      const std::string name = std::filesystem::path(folder).filename().string();
      for (const int threads : {2, 1}) {
        const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
        const std::string heading =
            name + ", " + std::to_string(threads) + " thread(s), fastest of " + std::to_string(repeats);
        std::fputs(
            bench::format_frame_to_frame(heading, bench::run_frame_to_frame(*data, frames, repeats)).c_str(),
            stdout);
      }
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
