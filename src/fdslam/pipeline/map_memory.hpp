#pragma once
// Bounded memory: closed sub-maps that tracking no longer reads are kept compact (map/volume_handle.hpp)
// and, when the process's memory passes a budget, the oldest of them go to disk. Readers (loop
// verification, relocalisation, fusion, saving) pin a volume and get it back whole; a cold one is freed
// again when they let go. The codec is lossless, so results do not change, only where the bytes live.
#include <cstddef>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "fdslam/map/volume_handle.hpp"
#include "fdslam/pipeline/keyframe_images.hpp"

namespace fdslam::pipeline {

struct MapMemoryConfig {
  bool compact = true;  ///< closed sub-maps other than the recent ones are kept compact while unread
  /// Process memory (MiB, resident set) that compact sub-maps spill to disk to stay under, with room left
  /// for the decodes and encodes that may run at once (six times the largest sub-map); 0: never spill.
  double budget_mb = 1024.0;
  int keep_recent = 2;  ///< closed sub-maps before the active one that stay resident (hand-over, back-end)
  /// Where spilled sub-maps go ("": the system's temporary directory), in a folder of the run's own that is
  /// removed at the end.
  std::string spill_folder;

  /// Throws InputError naming the field for values that cannot work.
  void validate() const;
};

/// What the policy moves of one sub-map: its volume and its keyframe's images (either may be null).
struct SubmapStorage {
  std::shared_ptr<map::VolumeHandle> volume;
  std::shared_ptr<KeyframeImages> keyframe;
};

/// Where the sub-maps' volumes are (map_memory_bytes counts resident and compact ones).
struct MapMemoryReport {
  std::size_t resident = 0, compact = 0, on_disk = 0;  ///< sub-maps in each state
  std::size_t compactions = 0, spills = 0;             ///< done so far
  /// Tasks that ended with the process over the budget (with the headroom) and nothing left to spill: the
  /// budget is below what the process needs with every closed sub-map on disk.
  std::size_t short_of_budget = 0;
  std::string error;  ///< the first spill that failed ("" none)
};

/// The policy. Thread-safety: update(), wait() and report() from one thread (the system's); the work runs on
/// one background task at a time, through the handles' own locks.
class MapMemory {
 public:
  explicit MapMemory(MapMemoryConfig config);
  /// Waits for the task and removes the run's spill folder: destroy it after the last reader of a volume.
  ~MapMemory();
  MapMemory(const MapMemory&) = delete;
  MapMemory& operator=(const MapMemory&) = delete;

  /// `submaps` oldest first; `warm[i]`: sub-map i's volume stays resident (at once). The others are made
  /// cold and compacted with their keyframes, and spilled oldest first while the process is over the
  /// budget, on a background task. Returns false, starting no task, while the previous one runs (call
  /// again later).
  bool update(const std::vector<SubmapStorage>& submaps, const std::vector<bool>& warm);
  /// Whether the process is over the budget (with the decode headroom) while a compact sub-map could still
  /// go to disk and no task runs: then update() should be called again even if no sub-map changed, since
  /// the map and the rest of the process grow between sub-map changes. Reads /proc (a few microseconds).
  bool should_spill(const std::vector<SubmapStorage>& submaps) const;
  /// Blocks until the running task (if any) is done.
  void wait();
  MapMemoryReport report(const std::vector<SubmapStorage>& submaps) const;

 private:
  void run(std::vector<SubmapStorage> cold);
  /// The resident set plus room for concurrent decodes and an encode, less the budget (bytes; > 0: over).
  double over_budget_bytes() const;
  std::string spill_path(const std::string& name);  // a new file in the run's spill folder (made when needed)

  MapMemoryConfig config_;
  std::string folder_;           // this run's folder inside the spill folder ("" until the first spill)
  std::size_t compactions_ = 0;  // written by the task, read after wait()/ready
  std::size_t spills_ = 0;
  std::size_t short_of_budget_ = 0;
  std::size_t spill_counter_ = 0;
  std::size_t largest_volume_ = 0;  // bytes of the largest resident volume compacted so far
  std::string error_;
  std::future<void> task_;
};

/// The process's resident set now (bytes; 0 where /proc is missing).
std::size_t current_rss_bytes();

}  // namespace fdslam::pipeline
