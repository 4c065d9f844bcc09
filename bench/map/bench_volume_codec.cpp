// Sizes and speeds of the saved-volume codecs (issue 19) on real data: RedKitchen frames integrated at their
// reference poses into one volume (a sub-map's worth: 200 frames by default), then each codec encoded and
// decoded five times.
//   bench_volume_codec [FOLDER] [FRAMES]
// Prints, per codec: bytes on disk against the volume's memory_bytes(), and median encode / decode ms
// (decode includes rebuilding the hash table and surface flags).
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fdslam/core/timer.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/map/volume_codec.hpp"

namespace {

using namespace fdslam;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Candidate {
  const char* name;
  map::VolumeCodecConfig config;
};

int run(const std::string& folder, std::size_t frames) {
  const auto dataset = io::open_dataset(folder);
  map::TsdfVolume volume;
  for (std::size_t i = 0; i < std::min(frames, dataset->size()); ++i) {
    const RgbdFrame f = dataset->frame(i);
    if (f.T_world_camera) volume.integrate(f, dataset->camera(), *f.T_world_camera);
  }
  const double memory_mb = double(volume.memory_bytes()) / 1e6;
  const double raw_mb = double(volume.num_blocks() * (sizeof(map::VoxelBlock) + 12)) / 1e6;
  std::printf("volume: %zu frames, %zu blocks, %.1f MB in memory, %.1f MB of blocks\n", frames,
              volume.num_blocks(), memory_mb, raw_mb);
  std::printf("%-22s %10s %9s %11s %11s\n", "codec", "MB", "x memory", "encode ms", "decode ms");
  using map::VolumeCodec;
  const Candidate candidates[] = {
      {"none", {VolumeCodec::None, 0, false}},           {"lz4", {VolumeCodec::Lz4, 0, false}},
      {"lz4 shuffled", {VolumeCodec::Lz4, 0, true}},     {"zstd -1", {VolumeCodec::Zstd, -1, false}},
      {"zstd 1", {VolumeCodec::Zstd, 1, false}},         {"zstd -1 shuffled", {VolumeCodec::Zstd, -1, true}},
      {"zstd 1 shuffled", {VolumeCodec::Zstd, 1, true}}, {"zstd 3 shuffled", {VolumeCodec::Zstd, 3, true}},
      {"zstd 9 shuffled", {VolumeCodec::Zstd, 9, true}},
  };
  for (const Candidate& c : candidates) {
    std::vector<double> encode, decode;
    std::size_t bytes = 0;
    for (int k = 0; k < 5; ++k) {
      Stopwatch w;
      const std::vector<std::uint8_t> out = map::encode_volume(volume, c.config);
      encode.push_back(w.elapsed_ms());
      bytes = out.size();
      w.reset();
      const map::TsdfVolume back = map::decode_volume(out.data(), out.size(), c.name);
      decode.push_back(w.elapsed_ms());
      if (back.num_blocks() != volume.num_blocks()) {
        std::fprintf(stderr, "%s: %zu blocks back of %zu\n", c.name, back.num_blocks(), volume.num_blocks());
        return 1;
      }
    }
    std::printf("%-22s %10.2f %9.3f %11.1f %11.1f\n", c.name, double(bytes) / 1e6,
                double(bytes) / 1e6 / memory_mb, median(encode), median(decode));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Saved-volume codecs: size and speed on RedKitchen");
  std::string folder = std::string(FDSLAM_DATA_DIR) + "/7scenes_redkitchen";
  std::size_t frames = 200;
  app.add_option("FOLDER", folder, "Data set with ground-truth poses (default: RedKitchen)");
  app.add_option("FRAMES", frames, "Frames to integrate (default 200: about one sub-map)");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(folder, frames);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_volume_codec: %s\n", e.what());
    return 1;
  }
}
