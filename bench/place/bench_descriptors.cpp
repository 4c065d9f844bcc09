// Times what describing one sub-map costs: its zero-level cloud (extract_cloud) and the descriptor network
// (k-NN, local branch, NMS, global branch), for several point budgets N.
//   bench_descriptors [FOLDER] [--frames 200] [--repeats 15] [--points 1024,2048,4096,8192]
// The sub-map is RedKitchen's first FRAMES frames fused at their reference poses (the first camera is the
// sub-map frame, as in fdslam's sub-maps; fdslam run closed 5 sub-maps over its 1000 frames). The network has
// random weights: its cost does not depend on them.
#include <malloc.h>

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/eval/stats.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/place/descriptor_model.hpp"

namespace {

fdslam::map::TsdfVolume fuse(const std::string& folder, std::size_t frames) {
  using namespace fdslam;
  const auto dataset = io::open_dataset(folder);
  map::TsdfVolume volume;
  std::optional<Pose> T_world_submap;
  for (std::size_t i = 0; i < dataset->size() && i < frames; ++i) {
    const RgbdFrame f = dataset->frame(i);
    if (!f.T_world_camera) continue;
    if (!T_world_submap) T_world_submap = *f.T_world_camera;
    volume.integrate(f, dataset->camera(), T_world_submap->inverse() * *f.T_world_camera);
  }
  return volume;
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);  // as fdslam's main: freed memory is kept (DEVELOPERS.md)
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app{"Times sub-map cloud extraction and the descriptor network for several point budgets"};
  std::string folder = std::string(FDSLAM_DATA_DIR) + "/7scenes_redkitchen";
  std::size_t frames = 200, repeats = 15;
  std::string points = "1024,2048,4096,8192";
  int threads = int(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("FOLDER", folder,
                 "Data set with reference poses (default: RedKitchen under FDSLAM_DATA_DIR)");
  app.add_option("--frames", frames, "Frames fused into the sub-map (default 200)")
      ->check(CLI::PositiveNumber);
  app.add_option("--repeats", repeats, "Timed runs per budget (default 15)")->check(CLI::PositiveNumber);
  app.add_option("--points", points, "Point budgets N, comma-separated (default 1024,2048,4096,8192)");
  app.add_option("--threads", threads, "libtorch and TBB threads (default: all cores)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    using namespace fdslam;
    place::set_inference_threads(threads);
    const map::TsdfVolume volume = fuse(folder, frames);
    std::printf("sub-map: %zu frames of %s, %zu blocks; %d threads\n", frames, folder.c_str(),
                volume.num_blocks(), threads);
    const place::DescriptorModel model;
    std::printf("%6s %8s %8s %10s %10s %10s %10s\n", "N", "points", "leaf mm", "cloud ms", "network ms",
                "total ms", "keypoints");
    for (const std::string_view field : io::split_fields(points)) {
      place::CloudConfig config;
      double n = 0.0;
      if (!io::parse_double(field, n) || n < 64)
        throw InputError("--points: '" + std::string(field) + "' is not a budget >= 64");
      config.max_points = std::size_t(n);
      std::vector<double> cloud_ms, net_ms, total_ms;
      place::CloudExtraction e;
      place::CloudDescriptors d;
      for (std::size_t r = 0; r < repeats; ++r) {
        Stopwatch w;
        e = place::extract_cloud(volume, config);
        cloud_ms.push_back(w.elapsed_ms());
        Stopwatch w2;
        d = model.describe(e.cloud);
        net_ms.push_back(w2.elapsed_ms());
        total_ms.push_back(w.elapsed_ms());
      }
      std::printf("%6zu %8zu %8.1f %10.2f %10.2f %10.2f %10zu\n", config.max_points, e.cloud.size(),
                  1000.0 * e.leaf, eval::median(cloud_ms), eval::median(net_ms), eval::median(total_ms),
                  d.keypoints.size());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_descriptors: error: %s\n", e.what());
    return 2;
  }
}
