// Integrates real 7-Scenes RedKitchen frames at their reference poses and times integration and ray-casting.
//   bench_tsdf [FOLDER] [FRAMES] [STRIDE]     (bench_tsdf --help)
// Prints median / p90 ms for integrate (640x480; the AVX2 and the scalar kernel on the same frames) and
// ray-cast (640x480, 320x240, after frame 100), then the map's blocks and memory, the mesh, and the surface
// points a splatting renderer would need.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fdslam/core/timer.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/map/tsdf_volume.hpp"

namespace {

struct Stats {
  std::vector<double> ms;
  void print(const char* name) {
    if (ms.empty()) return;
    std::sort(ms.begin(), ms.end());
    const auto at = [&](double q) { return ms[static_cast<std::size_t>(q * double(ms.size() - 1))]; };
    std::printf("%-22s n=%4zu  median %7.2f ms  p90 %7.2f ms  min %7.2f ms\n", name, ms.size(), at(0.5),
                at(0.9), ms.front());
  }
};

/// What a renderer that splats surface points would have to redo per ray-cast (docs/records/rendering.md, forward
/// splatting): the surface points of the map (extract_point_cloud: the zero crossings on voxel edges with
/// colour and normal) and their cost per block, and the blocks one frame writes (frames integrated alone).
void print_splatting_inputs(const fdslam::io::Dataset& dataset, const fdslam::PinholeCamera& camera,
                            const fdslam::map::TsdfVolume& volume, std::size_t frames) {
  using namespace fdslam;
  double ms[3];
  std::size_t points = 0;
  for (double& t : ms) {
    Stopwatch w;
    points = volume.extract_point_cloud().vertices.size();
    t = w.elapsed_ms();
  }
  std::sort(ms, ms + 3);
  const double per_block_us = 1000.0 * ms[1] / double(std::max<std::size_t>(volume.num_blocks(), 1));
  std::printf("surface points: %zu in %.0f ms (median of 3), %.1f us per block\n", points, ms[1],
              per_block_us);
  std::vector<double> blocks;
  for (std::size_t i = 0; i < dataset.size() && blocks.size() < 10 && i < frames; i += frames / 10 + 1) {
    const RgbdFrame f = dataset.frame(i);
    if (!f.T_world_camera) continue;
    map::TsdfVolume alone(volume.config());
    alone.integrate(f, camera, *f.T_world_camera);
    blocks.push_back(double(alone.num_blocks()));
  }
  if (blocks.empty()) return;
  std::sort(blocks.begin(), blocks.end());
  const double median = blocks[blocks.size() / 2];
  std::printf("blocks one frame writes: median %.0f of %zu frames; their surface points take ~%.1f ms\n",
              median, blocks.size(), median * per_block_us / 1000.0);
}

/// Integrates `frames` frames (every `stride`-th) of `folder` and prints the timings.
int run(const std::string& folder, std::size_t frames, std::size_t stride) {
  using namespace fdslam;
  const auto dataset = io::open_dataset(folder);
  const PinholeCamera camera = dataset->camera();
  const PinholeCamera half = camera.scaled(0.5);
  map::TsdfVolume volume;
  map::TsdfConfig scalar_config;
  scalar_config.simd = false;
  map::TsdfVolume scalar_volume(scalar_config);  // the same frames with the scalar kernel, interleaved
  Stats integrate, integrate_scalar, ray_full, ray_half;
  SurfaceImage full_image, half_image;
  double valid_full = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < dataset->size() && count < frames; i += stride, ++count) {
    const RgbdFrame f = dataset->frame(i);
    if (!f.T_world_camera) continue;
    Stopwatch w;
    volume.integrate(f, camera, *f.T_world_camera);
    integrate.ms.push_back(w.elapsed_ms());
    w.reset();
    scalar_volume.integrate(f, camera, *f.T_world_camera);
    integrate_scalar.ms.push_back(w.elapsed_ms());
    if (count < 100) continue;
    w.reset();
    volume.raycast(camera, *f.T_world_camera, full_image);
    ray_full.ms.push_back(w.elapsed_ms());
    w.reset();
    volume.raycast(half, *f.T_world_camera, half_image);
    ray_half.ms.push_back(w.elapsed_ms());
    valid_full += double(full_image.num_valid()) / double(camera.width * camera.height);
  }
  std::printf("frames %zu (stride %zu) of %s, voxel %.3f m, truncation %.3f m\n", count, stride,
              folder.c_str(), volume.config().voxel_size, volume.config().truncation);
  integrate.print(volume.uses_avx2() ? "integrate 640x480 avx2" : "integrate 640x480");
  integrate_scalar.print("integrate (scalar)");
  ray_full.print("raycast 640x480");
  ray_half.print("raycast 320x240");
  if (!ray_full.ms.empty())
    std::printf("raycast valid pixels: %.1f %%\n", 100.0 * valid_full / ray_full.ms.size());
  std::printf("blocks %zu, %zu bytes/block, memory %.1f MiB\n", volume.num_blocks(),
              map::TsdfVolume::kBytesPerBlock, volume.memory_bytes() / 1048576.0);
  Stopwatch w;
  const auto mesh = volume.extract_mesh();
  std::printf("mesh: %zu vertices, %zu triangles in %.0f ms\n", mesh.vertices.size(), mesh.triangles.size(),
              w.elapsed_ms());
  print_splatting_inputs(*dataset, camera, volume, count);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "bench_tsdf: times TSDF integration (AVX2 and scalar) and ray-casting (640x480, 320x240)\n"
      "on real frames at their reference poses.");
  std::string folder = std::string(FDSLAM_DATA_DIR) + "/7scenes_redkitchen";
  std::size_t frames = 300, stride = 1;
  app.add_option("folder", folder, "Data set with reference poses")->capture_default_str();
  app.add_option("frames", frames, "Frames to integrate (ray-casts are timed after frame 100)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("stride", stride, "Use every STRIDE-th frame")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    return run(folder, frames, stride);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_tsdf: %s\n", e.what());
    return 2;
  }
}
