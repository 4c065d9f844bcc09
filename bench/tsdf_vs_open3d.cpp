// Integrate + ray-cast, fdslam's TSDF side by side with Open3D 0.16's VoxelBlockGrid on the same frames,
// poses, voxel size, truncation and resolution, both ray-casts rendering points, normals and colour. Prints
// medians and the ratio at 640x480 and 320x240 (and Open3D's time for depth + colour only).
//   bench_tsdf_vs_open3d [DATA_FOLDER] [FRAMES] [--open3d-block N]   (default: RedKitchen, 200, 8; --help)
// Open3D gets 8^3-voxel blocks, as fdslam's: of 4^3, 8^3 and its default 16^3 it is Open3D's fastest here
// (640x480, one sitting: integrate 15.6 / 16.0 / 30.7 ms, ray-cast 91.6 / 107.0 / 128.9 ms).
// Both ray-casts allocate their output images per call. The process keeps freed memory (the malloc settings
// of the fdslam app), as a SLAM process would: else every call's fresh pages are faulted in again, which on
// this virtual machine cost our 640x480 ray-cast ~20 ms and Open3D's ~30 ms a call.
#include <malloc.h>

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgproc.hpp>

#include "fdslam/core/timer.hpp"
#include "fdslam/eval/stats.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "open3d_tsdf.hpp"

namespace {

using fdslam::Pose;
using fdslam::Stopwatch;

struct Timings {
  std::vector<double> integrate, raycast, raycast_alt;
};

struct Frame {
  cv::Mat depth_m, depth_mm, rgb;
  Pose T_world_camera;
};

cv::Mat to_millimetres(const cv::Mat& depth_m) {
  cv::Mat mm;
  depth_m.convertTo(mm, CV_16UC1, 1000.0);
  return mm;
}

// Frames resized by `factor` (nearest for depth so no depth is invented across edges).
std::vector<Frame> load(const fdslam::io::Dataset& dataset, std::size_t count, int factor) {
  std::vector<Frame> frames;
  for (std::size_t i = 0; i < count && i < dataset.size(); ++i) {
    const auto f = dataset.frame(i);
    if (!f.T_world_camera) continue;
    Frame out;
    cv::resize(f.depth, out.depth_m, {}, 1.0 / factor, 1.0 / factor, cv::INTER_NEAREST);
    cv::resize(f.colour, out.rgb, {}, 1.0 / factor, 1.0 / factor, cv::INTER_AREA);
    out.depth_mm = to_millimetres(out.depth_m);
    out.T_world_camera = *f.T_world_camera;
    frames.push_back(std::move(out));
  }
  return frames;
}

/// Per frame: integrate, ray-cast, and (when given) a second ray-cast variant from the same pose.
template <class Integrate, class Raycast>
Timings run(const std::vector<Frame>& frames, Integrate integrate, Raycast raycast,
            const std::function<void(const Frame&)>& raycast_alt = {}) {
  Timings t;
  for (const auto& f : frames) {
    Stopwatch clock;
    integrate(f);
    t.integrate.push_back(clock.elapsed_ms());
    clock.reset();
    raycast(f);
    t.raycast.push_back(clock.elapsed_ms());
    if (!raycast_alt) continue;
    clock.reset();
    raycast_alt(f);
    t.raycast_alt.push_back(clock.elapsed_ms());
  }
  return t;
}

void compare(const fdslam::io::Dataset& dataset, std::size_t count, int factor, int open3d_block) {
  const auto camera = dataset.camera().scaled(1.0 / factor);
  const auto frames = load(dataset, count, factor);
  fdslam::map::TsdfConfig config;
  fdslam::map::TsdfVolume ours(config);
  const Timings a = run(
      frames, [&](const Frame& f) { ours.integrate(f.depth_m, f.rgb, camera, f.T_world_camera); },
      [&](const Frame& f) { ours.raycast(camera, f.T_world_camera); });
  fdslam::bench::Open3dTsdf theirs(config.voxel_size, config.truncation / config.voxel_size, config.max_depth,
                                   open3d_block);
  using Outputs = fdslam::bench::Open3dTsdf::Outputs;
  const Timings b = run(
      frames, [&](const Frame& f) { theirs.integrate(f.depth_mm, f.rgb, camera, f.T_world_camera); },
      [&](const Frame& f) { theirs.raycast(camera, f.T_world_camera, Outputs::VertexNormalColour); },
      [&](const Frame& f) { theirs.raycast(camera, f.T_world_camera, Outputs::DepthColour); });
  using fdslam::eval::median;
  const double ai = median(a.integrate), ar = median(a.raycast), bi = median(b.integrate),
               br = median(b.raycast), br_depth = median(b.raycast_alt);
  std::printf("%dx%d, %zu frames, voxel %.3f m, truncation %.3f m\n", camera.width, camera.height,
              frames.size(), config.voxel_size, config.truncation);
  std::printf("  %-22s %10s %10s %10s\n", "median ms", "integrate", "ray-cast", "sum");
  std::printf("  %-22s %10.2f %10.2f %10.2f   (%zu blocks of %d^3)\n", "fdslam", ai, ar, ai + ar,
              ours.num_blocks(), fdslam::map::kBlockSize);
  std::printf("  %-22s %10.2f %10.2f %10.2f   (%ld blocks of %d^3)\n", "Open3D VoxelBlockGrid", bi, br,
              bi + br, theirs.num_blocks(), open3d_block);
  std::printf("  %-22s %10.1fx %9.1fx %9.1fx\n", "speed-up", bi / ai, br / ar, (bi + br) / (ai + ar));
  std::printf(
      "  (ray-casts render points, normals and colour on both sides; Open3D asked for depth + colour only:\n"
      "   %.2f ms ray-cast, speed-up %.1fx ray-cast, %.1fx sum)\n",
      br_depth, br_depth / ar, (bi + br_depth) / (ai + ar));
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app(
      "bench_tsdf_vs_open3d: integrate + ray-cast, fdslam's TSDF against Open3D's VoxelBlockGrid on the\n"
      "same frames, poses, voxel size and resolution (640x480 and 320x240).");
  std::string folder = std::string(FDSLAM_DATA_DIR) + "/7scenes_redkitchen";
  std::size_t count = 200;
  int open3d_block = fdslam::map::kBlockSize;
  app.add_option("folder", folder, "Data set with reference poses")->capture_default_str();
  app.add_option("frames", count, "Frames per resolution")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--open3d-block", open3d_block,
                 "Open3D's voxels per block edge (8 as fdslam's, Open3D's fastest here; its default is 16)")
      ->check(CLI::IsMember({4, 8, 16, 32}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto dataset = fdslam::io::open_dataset(folder);
    compare(*dataset, count, 1, open3d_block);
    compare(*dataset, count, 2, open3d_block);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_tsdf_vs_open3d: %s\n", e.what());
    return 2;
  }
  return 0;
}
