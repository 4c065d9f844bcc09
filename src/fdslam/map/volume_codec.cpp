#include "fdslam/map/volume_codec.hpp"

#include <cstring>
#include <limits>
#include <memory>

#include <lz4.h>
#include <tbb/blocked_range.h>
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

/// Writes / reads fixed-size little-endian fields (x86 and ARM are little-endian; static_assert below).
struct Writer {
  std::uint8_t* p;
  template <typename T>
  void put(const T& v) {
    std::memcpy(p, &v, sizeof(T));
    p += sizeof(T);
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

/// The header into out[0, kHeaderBytes).
void write_header(const Header& h, std::uint8_t* out) {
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

/// Transposes an 8x8 byte matrix held as eight little-endian words (x[r] byte c -> x[c] byte r): swap the
/// off-diagonal 4x4, then 2x2, then 1x1 blocks (each stage an xor-swap under a mask). Its own inverse.
void transpose_8x8_bytes(std::uint64_t x[8]) {
  for (int i = 0; i < 4; ++i) {
    const std::uint64_t t = ((x[i] >> 32) ^ x[i + 4]) & 0x00000000FFFFFFFFull;
    x[i] ^= t << 32;
    x[i + 4] ^= t;
  }
  for (const int i : {0, 1, 4, 5}) {
    const std::uint64_t t = ((x[i] >> 16) ^ x[i + 2]) & 0x0000FFFF0000FFFFull;
    x[i] ^= t << 16;
    x[i + 2] ^= t;
  }
  for (const int i : {0, 2, 4, 6}) {
    const std::uint64_t t = ((x[i] >> 8) ^ x[i + 1]) & 0x00FF00FF00FF00FFull;
    x[i] ^= t << 8;
    x[i + 1] ^= t;
  }
}

/// The voxels of `blocks` as eight byte planes: byte k of voxel i at out[k * voxels + i], eight voxels at a
/// time (byte-wise strided loops ran at ~0.7 GB/s).
void shuffle_voxels(const std::vector<const VoxelBlock*>& blocks, std::uint8_t* out) {
  const std::size_t voxels = blocks.size() * kBlockVoxels, groups_per_block = kBlockVoxels / 8;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, voxels / 8, 1024), [&](const auto& r) {
    std::uint64_t x[8];
    for (std::size_t g = r.begin(); g < r.end(); ++g) {
      std::memcpy(x, blocks[g / groups_per_block]->voxels + 8 * (g % groups_per_block), 64);
      transpose_8x8_bytes(x);
      for (std::size_t k = 0; k < 8; ++k) std::memcpy(out + k * voxels + 8 * g, &x[k], 8);
    }
  });
}

/// The inverse of shuffle_voxels for block b of n: its 64 groups of 8 voxels from the byte planes `in`.
void unshuffle_block(const std::uint8_t* in, std::size_t n, std::size_t b, VoxelBlock& block) {
  const std::size_t voxels = n * kBlockVoxels, groups_per_block = kBlockVoxels / 8;
  std::uint64_t x[8];
  for (std::size_t j = 0; j < groups_per_block; ++j) {
    const std::size_t g = b * groups_per_block + j;
    for (std::size_t k = 0; k < 8; ++k) std::memcpy(&x[k], in + k * voxels + 8 * g, 8);
    transpose_8x8_bytes(x);
    std::memcpy(block.voxels + 8 * j, x, 64);
  }
}

/// Coordinates then voxels of every block, in pool order, into raw[0, blocks x (12 + 4096)).
void write_raw_payload(const TsdfVolume& volume, bool shuffle, std::uint8_t* raw) {
  const std::size_t n = volume.num_blocks();
  std::vector<const VoxelBlock*> blocks(n);
  for (std::size_t b = 0; b < n; ++b) {
    const auto i = static_cast<std::int32_t>(b);
    std::memcpy(raw + b * kCoordBytes, volume.pool().coord(i).data(), kCoordBytes);
    blocks[b] = &volume.pool().block(i);
  }
  std::uint8_t* voxels = raw + n * kCoordBytes;
  if (shuffle) return shuffle_voxels(blocks, voxels);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t b) {
    std::memcpy(voxels + b * kVoxelBytes, blocks[b]->voxels, kVoxelBytes);
  });
}

/// Compresses raw[0, raw_bytes) into out (resized to what it takes).
void compress(const std::uint8_t* raw, std::size_t raw_bytes, const VolumeCodecConfig& c,
              std::vector<std::uint8_t>& out, std::size_t at) {
  switch (c.codec) {
    case VolumeCodec::None:
      out.resize(at + raw_bytes);
      std::memcpy(out.data() + at, raw, raw_bytes);
      return;
    case VolumeCodec::Zstd: {
      out.resize(at + ZSTD_compressBound(raw_bytes));
      const std::size_t n = ZSTD_compress(out.data() + at, out.size() - at, raw, raw_bytes, c.level);
      if (ZSTD_isError(n)) throw InputError(std::string("zstd: ") + ZSTD_getErrorName(n));
      out.resize(at + n);
      return;
    }
    case VolumeCodec::Lz4: {
      if (raw_bytes > LZ4_MAX_INPUT_SIZE)
        throw InputError("a volume of " + std::to_string(raw_bytes) +
                         " bytes is too large for lz4 (at most " + std::to_string(LZ4_MAX_INPUT_SIZE) +
                         "): use zstd");
      const int bound = LZ4_compressBound(static_cast<int>(raw_bytes));
      out.resize(at + static_cast<std::size_t>(bound));
      const int n =
          LZ4_compress_default(reinterpret_cast<const char*>(raw), reinterpret_cast<char*>(out.data() + at),
                               static_cast<int>(raw_bytes), bound);
      if (n <= 0) throw InputError("lz4 compression failed");
      out.resize(at + static_cast<std::size_t>(n));
      return;
    }
  }
  throw InputError("unknown volume codec " + std::to_string(static_cast<std::uint32_t>(c.codec)));
}

/// Decompresses the payload of `h` into raw (h.raw_bytes); false when it does not give exactly that.
bool decompress(const Header& h, const std::uint8_t* payload, std::uint8_t* raw) {
  switch (h.codec) {
    case VolumeCodec::None:
      if (h.payload_bytes != h.raw_bytes) return false;
      std::memcpy(raw, payload, h.raw_bytes);
      return true;
    case VolumeCodec::Zstd: {
      const std::size_t n = ZSTD_decompress(raw, h.raw_bytes, payload, h.payload_bytes);
      return !ZSTD_isError(n) && n == h.raw_bytes;
    }
    case VolumeCodec::Lz4: {
      if (h.raw_bytes > LZ4_MAX_INPUT_SIZE ||
          h.payload_bytes > std::uint64_t(std::numeric_limits<int>::max()))
        return false;
      const int n = LZ4_decompress_safe(reinterpret_cast<const char*>(payload), reinterpret_cast<char*>(raw),
                                        static_cast<int>(h.payload_bytes), static_cast<int>(h.raw_bytes));
      return n >= 0 && std::uint64_t(n) == h.raw_bytes;
    }
  }
  return false;
}

/// Whether the payload can decompress to raw_bytes, checked before that much memory is allocated: zstd
/// states its content size, lz4 expands at most 255x, no codec not at all.
bool payload_can_hold(const Header& h, const std::uint8_t* payload) {
  switch (h.codec) {
    case VolumeCodec::None:
      return h.payload_bytes == h.raw_bytes;
    case VolumeCodec::Zstd:
      return ZSTD_getFrameContentSize(payload, h.payload_bytes) == h.raw_bytes;
    case VolumeCodec::Lz4:
      return h.raw_bytes <= 255 * h.payload_bytes + 16;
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
  if (h.codec != VolumeCodec::None && h.codec != VolumeCodec::Lz4 && h.codec != VolumeCodec::Zstd)
    throw InputError(what + ": unknown codec " + std::to_string(static_cast<std::uint32_t>(h.codec)));
  const std::uint64_t per_block = kCoordBytes + kVoxelBytes;
  if (h.blocks > std::numeric_limits<std::uint64_t>::max() / per_block || h.raw_bytes != h.blocks * per_block)
    throw InputError(what + ": inconsistent header (" + std::to_string(h.blocks) + " blocks, " +
                     std::to_string(h.raw_bytes) + " bytes)");
  if (!payload_can_hold(h, data + kHeaderBytes))
    throw InputError(what + ": corrupted (" + std::to_string(h.payload_bytes) +
                     " bytes of payload cannot hold " + std::to_string(h.raw_bytes) + ")");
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
  h.raw_bytes = h.blocks * (kCoordBytes + kVoxelBytes);
  const std::unique_ptr<std::uint8_t[]> raw(new std::uint8_t[h.raw_bytes]);  // not zeroed: all written
  write_raw_payload(volume, config.shuffle, raw.get());
  std::vector<std::uint8_t> out;
  compress(raw.get(), h.raw_bytes, config, out, kHeaderBytes);
  h.payload_bytes = out.size() - kHeaderBytes;
  write_header(h, out.data());
  h.checksum = checksum_of(out.data(), out.data() + kHeaderBytes, h.payload_bytes);
  std::memcpy(out.data() + kChecksumOffset, &h.checksum, sizeof(h.checksum));
  out.shrink_to_fit();  // the compressor's bound is near the raw size: kept bytes (compact volumes) need less
  return out;
}

TsdfVolume decode_volume(const std::uint8_t* data, std::size_t size, const std::string& what,
                         const TsdfConfig& base) {
  const Header h = checked_header(data, size, what);
  const std::unique_ptr<std::uint8_t[]> raw(new std::uint8_t[h.raw_bytes]);
  if (!decompress(h, data + kHeaderBytes, raw.get()))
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
    std::memcpy(c, raw.get() + b * kCoordBytes, kCoordBytes);
    if (!block_in_key_range(c[0], c[1], c[2]))
      throw InputError(what + ": block " + std::to_string(b) + " at (" + std::to_string(c[0]) + ", " +
                       std::to_string(c[1]) + ", " + std::to_string(c[2]) + ") is out of range");
    keys[b] = pack_block(c[0], c[1], c[2]);
  }
  const std::uint8_t* voxels = raw.get() + n * kCoordBytes;
  const bool shuffled = h.flags & kShuffled;
  const auto copy_block = [&](VoxelBlock& block, const Eigen::Vector3i&, std::size_t b) {
    if (shuffled)
      unshuffle_block(voxels, n, b, block);
    else
      std::memcpy(block.voxels, voxels + b * kVoxelBytes, kVoxelBytes);
  };
  // Block b is the b-th distinct key; with a key stored twice the copy is wrong, and the volume thrown away.
  const std::size_t distinct = volume.write_blocks({keys}, copy_block, 64).size();
  if (distinct != n)
    throw InputError(what + ": " + std::to_string(n - distinct) + " blocks are stored twice");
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
