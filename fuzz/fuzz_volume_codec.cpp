// libFuzzer target for saved TSDF volumes (map/volume_codec.hpp). Expected behaviour for any input: a
// volume or fdslam::InputError, never a crash, another exception (bad_alloc included) or a hang.
//
// Two modes, by the first byte's low bit:
// - 1: the rest is a file's bytes as they are (almost always refused at the header or the checksum);
// - 0: the rest patches a real encoded volume (triples: offset high, offset low, xor value; a final odd
//   byte truncates), then the checksum is stamped again (XXH64 of bytes 0-71 and 80-, the layout in
//   volume_codec.hpp), so that the header's fields, decompression and the block checks are reached.
// Build and run: see fuzz_text_parsers.cpp (target fuzz_volume_codec).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <xxhash.h>
#include <opencv2/core.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/map/volume_codec.hpp"

namespace {

using fdslam::InputError;

/// A small volume (a tilted plane seen once), encoded with each codec and shuffle setting.
const std::vector<std::vector<std::uint8_t>>& encoded_volumes() {
  static const std::vector<std::vector<std::uint8_t>> all = [] {
    fdslam::PinholeCamera camera;
    camera.width = 32;
    camera.height = 24;
    camera.fx = camera.fy = 30.0;
    camera.cx = 15.5;
    camera.cy = 11.5;
    cv::Mat depth(24, 32, CV_32FC1);
    for (int r = 0; r < 24; ++r)
      for (int c = 0; c < 32; ++c) depth.at<float>(r, c) = 1.0f + 0.01f * float(c);
    fdslam::map::TsdfVolume volume;
    volume.integrate(depth, cv::Mat(), camera, fdslam::Pose::Identity());
    std::vector<std::vector<std::uint8_t>> out;
    using fdslam::map::VolumeCodec;
    for (const VolumeCodec codec : {VolumeCodec::None, VolumeCodec::Lz4, VolumeCodec::Zstd})
      for (const bool shuffle : {false, true})
        out.push_back(fdslam::map::encode_volume(volume, {codec, 1, shuffle}));
    return out;
  }();
  return all;
}

void decode(const std::vector<std::uint8_t>& bytes) {
  try {
    const auto volume = fdslam::map::decode_volume(bytes.data(), bytes.size(), "fuzz.tsdf");
    if (volume.num_blocks() > bytes.size()) std::abort();  // every block came from the file
  } catch (const InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  if (data[0] & 1) {
    decode(std::vector<std::uint8_t>(data + 1, data + size));
    return 0;
  }
  const auto& volumes = encoded_volumes();
  std::vector<std::uint8_t> bytes = volumes[(data[0] >> 1) % volumes.size()];
  std::size_t k = 1;
  for (; k + 3 <= size; k += 3)
    bytes[((std::size_t(data[k]) << 8) | data[k + 1]) % bytes.size()] ^= data[k + 2];
  if (k < size) bytes.resize(bytes.size() - std::min<std::size_t>(bytes.size(), data[k]));
  if (bytes.size() >= 80) {
    XXH64_state_t* state = XXH64_createState();
    XXH64_reset(state, 0);
    XXH64_update(state, bytes.data(), 72);
    XXH64_update(state, bytes.data() + 80, bytes.size() - 80);
    const std::uint64_t sum = XXH64_digest(state);
    XXH64_freeState(state);
    std::memcpy(bytes.data() + 72, &sum, 8);
  }
  decode(bytes);
  return 0;
}
