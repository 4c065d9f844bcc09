#pragma once
// A sub-map's volume that may be kept compact (its volume_codec bytes in memory) or on disk while nothing
// reads it, and comes back whole when read (bounded memory, docs/records/map_storage.md). The map layer only
// provides the states; when to compact or spill is the pipeline's policy (pipeline/map_memory.hpp).
//
//   resident  the TsdfVolume (with, when it has not changed since, the compact bytes or the file too)
//   compact   the encoded bytes in memory (lz4 shuffled by default: ~0.28x, ~30 ms to decode a RedKitchen
//             sub-map)
//   on disk   the encoded bytes in a file the handle owns (removed with the handle)
//
// A handle is warm (kept resident once decoded) or cold. compact() and spill() make it cold: a cold
// volume is decoded for its readers and freed again when the last of them lets go, so readers that visit
// many old sub-maps (loop verification) never hold more than the ones they are reading.
//
// Thread-safety: every member may be called from any thread. pin() decodes under the handle's lock, so two
// readers of the same compact volume decode it once; a pinned volume is never freed. writable() is for the
// one thread that integrates (the active sub-map), while no other thread holds a pin or compacts it. The
// handle must outlive the pins it gave out.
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

  /// Holds `volume` resident and warm. `codec`: how compact() encodes it.
  explicit VolumeHandle(TsdfVolume volume, VolumeCodecConfig codec = default_codec());
  /// A cold handle on encode_volume bytes (a saved map's sub-map): decoded only when pinned. `what` names
  /// the bytes in errors; `config` as for decode_volume.
  VolumeHandle(std::vector<std::uint8_t> bytes, const std::string& what, const TsdfConfig& config,
               VolumeCodecConfig codec = default_codec());
  ~VolumeHandle();
  VolumeHandle(const VolumeHandle&) = delete;
  VolumeHandle& operator=(const VolumeHandle&) = delete;

  static VolumeCodecConfig default_codec() { return {VolumeCodec::Lz4, 1, /*shuffle=*/true}; }

  /// The volume, decoded from memory or disk when it is not resident; it stays resident while a returned
  /// pointer (or a copy of it) lives. Throws InputError when the stored copy cannot be read back (named).
  std::shared_ptr<const TsdfVolume> pin() const;
  /// The volume for writing (decoded first when needed); the handle becomes warm and the stored copies
  /// stale (dropped).
  TsdfVolume& writable();

  /// Makes the handle cold: encodes the volume into memory (unless an unchanged copy is stored already)
  /// and frees it. Returns true when it is freed now, false when a pin holds it (it is freed when the last
  /// pin goes). The encoding runs outside the lock: readers go on meanwhile.
  bool compact();
  /// compact(), then the bytes into `path` (written through a temporary and renamed) and out of memory.
  /// Returns false, leaving it compact, while pinned. Throws InputError naming the file when it cannot be
  /// written.
  bool spill(const std::string& path);
  /// Makes the handle warm again: the next pin() decodes it (when needed) and keeps it resident.
  void keep_resident();

  State state() const;
  bool cold() const;
  /// Bytes held in memory: the resident volume's and the compact copy's.
  std::size_t memory_bytes() const;
  /// The volume's integration settings (known in every state).
  const TsdfConfig& config() const { return config_; }

 private:
  void make_resident() const;  // with mutex_ held
  void unpin() const;
  bool free_if_unpinned() const;  // with mutex_ held

  mutable std::mutex mutex_;
  VolumeCodecConfig codec_;
  TsdfConfig config_;                           // integration settings for decoding
  std::string what_;                            // names the compact bytes in errors
  mutable std::shared_ptr<TsdfVolume> volume_;  // resident (null otherwise)
  std::vector<std::uint8_t> bytes_;             // compact copy (empty: none)
  std::string file_;                            // spilled copy ("" none)
  bool file_current_ = false;                   // file_ holds the volume as it is
  bool cold_ = false;                           // freed when the last pin goes
  mutable int pins_ = 0;                        // pin() results alive
  std::uint64_t version_ = 0;                   // counts writable() calls: a copy encoded before is stale
};

}  // namespace fdslam::map
