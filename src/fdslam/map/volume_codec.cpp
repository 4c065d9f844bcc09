#include "fdslam/map/volume_codec.hpp"

#include <cstring>
#include <limits>

#include <lz4.h>
#include <tbb/parallel_for.h>
#include <xxhash.h>
#include <zstd.h>

#include "fdslam/core/error.hpp"
#include "fdslam/io/binary_file.hpp"

namespace fdslam::map {
namespace {

constexpr char kMagic[8] = {'F', 'D', 'S', 'L', 'T', 'S', 'D', 'F'};
constexpr std::size_t kHeaderBytes = 80;
constexpr std::size_t kChecksumOffset = kHeaderBytes - 8;
constexpr std::size_t kCoordBytes = 3 * sizeof(std::int32_t);
constexpr std::size_t kVoxelBytes = sizeof(VoxelBlock);
constexpr std::uint32_t kShuffled = 1;

/// The header's fields in file order (VolumeHeader on disk: 80 bytes, little-endian).
struct Header {
  std::uint32_t version = kVolumeFormatVersion;
  VolumeCodec codec = VolumeCodec::Zstd;
  std::uint32_t flags = 0;
  double voxel_size = 0.0, truncation = 0.0, max_weight = 0.0;
  std::uint64_t blocks = 0, raw_bytes = 0, payload_bytes = 0, checksum = 0;
};

/// Appends / reads fixed-size little-endian fields (x86 and ARM are little-endian; static_assert below).
struct Writer {
  std::vector<std::uint8_t>& out;
  template <typename T>
  void put(const T& v) {
    const std::size_t at = out.size();
    out.resize(at + sizeof(T));  // (resize + memcpy: GCC 12 warns falsely on insert of a few bytes)
    std::memcpy(out.data() + at, &v, sizeof(T));
  }
};
struct Reader {
  const std::uint8_t* p;
  template <typename T>
  T get() {
    T v;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    return v;
  }
};
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the volume format is little-endian");

void write_header(const Header& h, std::vector<std::uint8_t>& out) {
  Writer w{out};
  for (const char c : kMagic) w.put(c);
  w.put(h.version);
  w.put(static_cast<std::uint32_t>(h.codec));
  w.put(h.flags);
  w.put(std::uint32_t{0});  // reserved
  w.put(h.voxel_size);
  w.put(h.truncation);
  w.put(h.max_weight);
  w.put(h.blocks);
  w.put(h.raw_bytes);
  w.put(h.payload_bytes);
  w.put(h.checksum);
}

Header read_header(const std::uint8_t* data) {
  Reader r{data + sizeof(kMagic)};
  Header h;
  h.version = r.get<std::uint32_t>();
  h.codec = static_cast<VolumeCodec>(r.get<std::uint32_t>());
  h.flags = r.get<std::uint32_t>();
  r.get<std::uint32_t>();
  h.voxel_size = r.get<double>();
  h.truncation = r.get<double>();
  h.max_weight = r.get<double>();
  h.blocks = r.get<std::uint64_t>();
  h.raw_bytes = r.get<std::uint64_t>();
  h.payload_bytes = r.get<std::uint64_t>();
  h.checksum = r.get<std::uint64_t>();
  return h;
}

/// XXH64 of the header without its checksum field, then the payload.
std::uint64_t checksum_of(const std::uint8_t* header, const std::uint8_t* payload,
                          std::size_t payload_bytes) {
  XXH64_state_t* state = XXH64_createState();
  XXH64_reset(state, 0);
  XXH64_update(state, header, kChecksumOffset);
  XXH64_update(state, payload, payload_bytes);
  const std::uint64_t sum = XXH64_digest(state);
  XXH64_freeState(state);
  return sum;
}

/// Byte k of voxel i goes to plane k at i: out[k * voxels + i] = in[i * 8 + k].
void shuffle_voxels(const std::uint8_t* in, std::uint8_t* out, std::size_t voxels) {
  tbb::parallel_for(std::size_t{0}, sizeof(Voxel), [&](std::size_t k) {
    std::uint8_t* plane = out + k * voxels;
    for (std::size_t i = 0; i < voxels; ++i) plane[i] = in[i * sizeof(Voxel) + k];
  });
}

/// The inverse of shuffle_voxels.
void unshuffle_voxels(const std::uint8_t* in, std::uint8_t* out, std::size_t voxels) {
  tbb::parallel_for(std::size_t{0}, sizeof(Voxel), [&](std::size_t k) {
    const std::uint8_t* plane = in + k * voxels;
    for (std::size_t i = 0; i < voxels; ++i) out[i * sizeof(Voxel) + k] = plane[i];
  });
}

/// Coordinates then voxels of every block, in pool order.
std::vector<std::uint8_t> raw_payload(const TsdfVolume& volume, bool shuffle) {
  const std::size_t n = volume.num_blocks();
  std::vector<std::uint8_t> raw(n * (kCoordBytes + kVoxelBytes));
  std::uint8_t* coords = raw.data();
  std::uint8_t* voxels = raw.data() + n * kCoordBytes;
  std::vector<std::uint8_t> interleaved(shuffle ? n * kVoxelBytes : 0);
  std::uint8_t* voxel_out = shuffle ? interleaved.data() : voxels;
  for (std::size_t b = 0; b < n; ++b) {
    const auto i = static_cast<std::int32_t>(b);
    const Eigen::Vector3i& c = volume.pool().coord(i);
    std::memcpy(coords + b * kCoordBytes, c.data(), kCoordBytes);
    std::memcpy(voxel_out + b * kVoxelBytes, volume.pool().block(i).voxels, kVoxelBytes);
  }
  if (shuffle) shuffle_voxels(interleaved.data(), voxels, n * kBlockVoxels);
  return raw;
}

std::vector<std::uint8_t> compress(const std::vector<std::uint8_t>& raw, const VolumeCodecConfig& c) {
  std::vector<std::uint8_t> out;
  switch (c.codec) {
    case VolumeCodec::None:
      return raw;
    case VolumeCodec::Zstd: {
      out.resize(ZSTD_compressBound(raw.size()));
      const std::size_t n = ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), c.level);
      if (ZSTD_isError(n)) throw InputError(std::string("zstd: ") + ZSTD_getErrorName(n));
      out.resize(n);
      return out;
    }
    case VolumeCodec::Lz4: {
      if (raw.size() > LZ4_MAX_INPUT_SIZE)
        throw InputError("a volume of " + std::to_string(raw.size()) +
                         " bytes is too large for lz4 (at most " + std::to_string(LZ4_MAX_INPUT_SIZE) +
                         "): use zstd");
      out.resize(static_cast<std::size_t>(LZ4_compressBound(static_cast<int>(raw.size()))));
      const int n =
          LZ4_compress_default(reinterpret_cast<const char*>(raw.data()), reinterpret_cast<char*>(out.data()),
                               static_cast<int>(raw.size()), static_cast<int>(out.size()));
      if (n <= 0) throw InputError("lz4 compression failed");
      out.resize(static_cast<std::size_t>(n));
      return out;
    }
  }
  throw InputError("unknown volume codec " + std::to_string(static_cast<std::uint32_t>(c.codec)));
}

/// The raw payload of `h` from its compressed bytes; false when they do not decompress to raw_bytes.
bool decompress(const Header& h, const std::uint8_t* payload, std::vector<std::uint8_t>& raw) {
  raw.resize(h.raw_bytes);
  switch (h.codec) {
    case VolumeCodec::None:
      if (h.payload_bytes != h.raw_bytes) return false;
      std::memcpy(raw.data(), payload, raw.size());
      return true;
    case VolumeCodec::Zstd: {
      const std::size_t n = ZSTD_decompress(raw.data(), raw.size(), payload, h.payload_bytes);
      return !ZSTD_isError(n) && n == raw.size();
    }
    case VolumeCodec::Lz4: {
      if (h.raw_bytes > LZ4_MAX_INPUT_SIZE ||
          h.payload_bytes > std::uint64_t(std::numeric_limits<int>::max()))
        return false;
      const int n =
          LZ4_decompress_safe(reinterpret_cast<const char*>(payload), reinterpret_cast<char*>(raw.data()),
                              static_cast<int>(h.payload_bytes), static_cast<int>(raw.size()));
      return n >= 0 && std::size_t(n) == raw.size();
    }
  }
  return false;
}

/// The header's checks, in the order a user can act on them; throws InputError naming `what`.
Header checked_header(const std::uint8_t* data, std::size_t size, const std::string& what) {
  if (size < kHeaderBytes || std::memcmp(data, kMagic, sizeof(kMagic)) != 0)
    throw InputError(what + ": not an fdslam TSDF volume (no FDSLTSDF header)");
  const Header h = read_header(data);
  if (h.version != kVolumeFormatVersion)
    throw InputError(what + ": written in volume format version " + std::to_string(h.version) +
                     "; this build reads version " + std::to_string(kVolumeFormatVersion) + " only");
  if (size - kHeaderBytes < h.payload_bytes)
    throw InputError(what + ": truncated (" + std::to_string(size) + " of " +
                     std::to_string(kHeaderBytes + h.payload_bytes) + " bytes)");
  if (size - kHeaderBytes > h.payload_bytes)
    throw InputError(what + ": " + std::to_string(size - kHeaderBytes - h.payload_bytes) +
                     " bytes after the volume's end");
  if (checksum_of(data, data + kHeaderBytes, h.payload_bytes) != h.checksum)
    throw InputError(what + ": corrupted (checksum mismatch)");
  const std::uint64_t per_block = kCoordBytes + kVoxelBytes;
  if (h.blocks > std::numeric_limits<std::uint64_t>::max() / per_block || h.raw_bytes != h.blocks * per_block)
    throw InputError(what + ": inconsistent header (" + std::to_string(h.blocks) + " blocks, " +
                     std::to_string(h.raw_bytes) + " bytes)");
  return h;
}

}  // namespace

std::vector<std::uint8_t> encode_volume(const TsdfVolume& volume, const VolumeCodecConfig& config) {
  Header h;
  h.codec = config.codec;
  h.flags = config.shuffle ? kShuffled : 0;
  h.voxel_size = volume.config().voxel_size;
  h.truncation = volume.config().truncation;
  h.max_weight = volume.config().max_weight;
  h.blocks = volume.num_blocks();
  const std::vector<std::uint8_t> raw = raw_payload(volume, config.shuffle);
  h.raw_bytes = raw.size();
  const std::vector<std::uint8_t> payload = compress(raw, config);
  h.payload_bytes = payload.size();
  std::vector<std::uint8_t> out;
  out.reserve(kHeaderBytes + payload.size());
  write_header(h, out);
  h.checksum = checksum_of(out.data(), payload.data(), payload.size());
  std::memcpy(out.data() + kChecksumOffset, &h.checksum, sizeof(h.checksum));
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

TsdfVolume decode_volume(const std::uint8_t* data, std::size_t size, const std::string& what,
                         const TsdfConfig& base) {
  const Header h = checked_header(data, size, what);
  std::vector<std::uint8_t> raw;
  if (!decompress(h, data + kHeaderBytes, raw))
    throw InputError(what + ": corrupted (the payload does not decompress to its stated size)");
  TsdfConfig config = base;
  config.voxel_size = h.voxel_size;
  config.truncation = h.truncation;
  config.max_weight = h.max_weight;
  config.validate(what);
  TsdfVolume volume(config);
  const std::size_t n = h.blocks;
  std::vector<BlockKey> keys(n);
  for (std::size_t b = 0; b < n; ++b) {
    std::int32_t c[3];
    std::memcpy(c, raw.data() + b * kCoordBytes, kCoordBytes);
    if (!block_in_key_range(c[0], c[1], c[2]))
      throw InputError(what + ": block " + std::to_string(b) + " at (" + std::to_string(c[0]) + ", " +
                       std::to_string(c[1]) + ", " + std::to_string(c[2]) + ") is out of range");
    keys[b] = pack_block(c[0], c[1], c[2]);
  }
  const std::vector<std::int32_t> blocks = volume.allocate({keys});
  if (blocks.size() != n)
    throw InputError(what + ": " + std::to_string(n - blocks.size()) + " blocks are stored twice");
  std::uint8_t* voxels = raw.data() + n * kCoordBytes;
  std::vector<std::uint8_t> interleaved;
  if (h.flags & kShuffled) {
    interleaved.resize(n * kVoxelBytes);
    unshuffle_voxels(voxels, interleaved.data(), n * kBlockVoxels);
    voxels = interleaved.data();
  }
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t b) {
    std::memcpy(volume.block(blocks[b]).voxels, voxels + b * kVoxelBytes, kVoxelBytes);
  });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64),
                    [&](const auto& r) { volume.update_surface_flags(blocks, r.begin(), r.end()); });
  return volume;
}

void write_volume_file(const TsdfVolume& volume, const std::string& path, const VolumeCodecConfig& config) {
  io::write_binary_file_atomically(path, encode_volume(volume, config));
}

TsdfVolume read_volume_file(const std::string& path, const TsdfConfig& base) {
  const std::vector<std::uint8_t> bytes = io::read_binary_file(path);
  return decode_volume(bytes.data(), bytes.size(), path, base);
}

}  // namespace fdslam::map
