#pragma once
// A TSDF volume as bytes, for saving maps: only the allocated blocks, compressed, behind a
// header with a magic, a format version and a checksum, so that a file of another version is refused and a
// truncated or corrupted one is detected, never read wrongly.
//
// Layout (little-endian): VolumeHeader, then `payload_bytes` of compressed payload. The payload is the
// block coordinates (3 x int32 per block) followed by the voxels (4 KiB per block); with `shuffle` the
// voxels are stored as eight byte planes (byte k of every voxel together: the TSDF's high bytes, the
// weights and the colours each vary slowly, so the planes compress far better than interleaved voxels).
//
// Thread-safety: encode_volume only reads the volume (may run with its other const users).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fdslam/map/tsdf_volume.hpp"

namespace fdslam::map {

/// The compressor of a volume's payload.
enum class VolumeCodec : std::uint32_t { None = 0, Lz4 = 1, Zstd = 2 };

struct VolumeCodecConfig {
  VolumeCodec codec = VolumeCodec::Zstd;  ///< see docs/records/map_storage.md for the measurements
  int level = 1;                          ///< zstd level (1-19; negative: faster); ignored otherwise
  bool shuffle = true;                    ///< voxels as byte planes before compression
};

/// The format version this build writes and reads.
inline constexpr std::uint32_t kVolumeFormatVersion = 1;

/// The serialised volume. The voxels' interpretation (voxel_size, truncation, max_weight) is stored;
/// the other TsdfConfig fields (integration and ray-casting ranges) are the reader's.
std::vector<std::uint8_t> encode_volume(const TsdfVolume& volume, const VolumeCodecConfig& config = {});

/// The volume back, bit for bit (blocks, voxels, surface flags), with `base`'s integration settings and the
/// stored voxel_size, truncation and max_weight. Throws InputError naming `what` (e.g. the file) for bytes
/// that are not a volume, another format version, a truncated or corrupted payload (checksum), or blocks
/// that do not add up.
TsdfVolume decode_volume(const std::uint8_t* data, std::size_t size, const std::string& what,
                         const TsdfConfig& base = {});

/// encode_volume into `path` (written through a temporary and renamed: never half a file); throws
/// InputError naming the file when it cannot be written.
void write_volume_file(const TsdfVolume& volume, const std::string& path,
                       const VolumeCodecConfig& config = {});
/// decode_volume of a file; throws InputError naming it when it is missing or unreadable too.
TsdfVolume read_volume_file(const std::string& path, const TsdfConfig& base = {});

}  // namespace fdslam::map
