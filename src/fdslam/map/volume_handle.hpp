#pragma once
// A sub-map's volume that may be kept compact (its volume_codec bytes in memory) or on disk while nothing
// reads it, and comes back whole when read (issue 19: bounded memory). The map layer only provides the
// states; when to compact or spill is the pipeline's policy.
//
//   resident  the TsdfVolume (with, when it has not changed since, the compact bytes or the file too)
//   compact   the encoded bytes in memory (lz4 shuffled by default: ~0.28x, ~30 ms to decode a RedKitchen
//             sub-map; docs/map_storage.md)
//   on disk   the encoded bytes in a file the handle owns (removed with the handle)
//
// Thread-safety: every member may be called from any thread. pin() decodes under the handle's lock, so two
// readers of the same compact volume decode it once; a volume that some pin() result still holds is never
// compacted or spilled. writable() is for the one thread that integrates (the active sub-map), while no
// other thread holds a pin.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/map/volume_codec.hpp"

namespace fdslam::map {

class VolumeHandle {
 public:
  enum class State { Resident, Compact, OnDisk };

  /// Holds `volume` resident. `codec`: how compact() encodes it.
  explicit VolumeHandle(TsdfVolume volume, VolumeCodecConfig codec = {VolumeCodec::Lz4, 1, /*shuffle=*/true});
  ~VolumeHandle();
  VolumeHandle(const VolumeHandle&) = delete;
  VolumeHandle& operator=(const VolumeHandle&) = delete;

  /// The volume, decoded from memory or disk when it is not resident. It stays resident while a returned
  /// pointer lives, and afterwards until the next compact() or spill(). Throws InputError when the spill
  /// file cannot be read back (named).
  std::shared_ptr<const TsdfVolume> pin() const;
  /// The volume for writing (decoded first when needed); the stored copies become stale and are dropped.
  TsdfVolume& writable();

  /// Encodes the volume into memory (unless an unchanged copy is stored already) and frees it. Returns
  /// false, changing nothing, while a pin() result holds it.
  bool compact();
  /// compact(), then the bytes into `path` (written through a temporary and renamed) and out of memory.
  /// Returns false while pinned. Throws InputError naming the file when it cannot be written.
  bool spill(const std::string& path);

  State state() const;
  /// Bytes held in memory: the resident volume's and the compact copy's.
  std::size_t memory_bytes() const;

 private:
  void make_resident() const;  // with mutex_ held

  mutable std::mutex mutex_;
  VolumeCodecConfig codec_;
  TsdfConfig config_;                           // integration settings for decoding
  mutable std::shared_ptr<TsdfVolume> volume_;  // resident (null otherwise)
  mutable std::vector<std::uint8_t> bytes_;     // compact copy (empty: none)
  std::string file_;                            // spilled copy ("" none)
  bool file_current_ = false;                   // file_ holds the volume as it is
};

}  // namespace fdslam::map
