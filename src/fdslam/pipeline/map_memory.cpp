#include "fdslam/pipeline/map_memory.hpp"

#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "fdslam/core/error.hpp"
#include "fdslam/pipeline/pipeline_fields.hpp"

namespace fdslam::pipeline {

namespace {

/// Gives freed pages back to the system: fdslam's main keeps freed memory for reuse (mallopt), so
/// without this a compacted volume's pages would stay in the resident set.
void release_free_memory() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

bool has_compact(const std::vector<SubmapStorage>& submaps) {
  return std::any_of(submaps.begin(), submaps.end(), [](const SubmapStorage& s) {
    return (s.volume && s.volume->state() == map::VolumeHandle::State::Compact) ||
           (s.keyframe && s.keyframe->state() == KeyframeImages::State::Compact);
  });
}

bool ready(const std::future<void>& f) {
  return !f.valid() || f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}

}  // namespace

void MapMemoryConfig::validate() const {
  validate_fields("map_memory", *this);
}

std::size_t current_rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t total = 0, resident = 0;
  if (!(statm >> total >> resident)) return 0;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

MapMemory::MapMemory(MapMemoryConfig config) : config_(std::move(config)) {
  config_.validate();
}

MapMemory::~MapMemory() {
  wait();
  if (folder_.empty()) return;
  std::error_code ec;
  std::filesystem::remove_all(folder_, ec);  // this run's own folder: nothing else is in it
}

void MapMemory::wait() {
  if (task_.valid()) task_.get();
}

bool MapMemory::update(const std::vector<SubmapStorage>& submaps, const std::vector<bool>& warm) {
  if (!config_.compact) return true;
  // Warm at once, even while the task runs: a sub-map the tracker now reads is decoded once and kept.
  std::vector<SubmapStorage> cold;
  for (std::size_t i = 0; i < submaps.size(); ++i) {
    if (i < warm.size() && warm[i]) {
      if (submaps[i].volume) submaps[i].volume->keep_resident();
    } else {
      cold.push_back(submaps[i]);
    }
  }
  if (!ready(task_)) return false;
  wait();
  if (cold.empty()) return true;
  task_ = std::async(std::launch::async, [this, cold = std::move(cold)]() mutable { run(std::move(cold)); });
  return true;
}

void MapMemory::run(std::vector<SubmapStorage> cold) {
  for (const SubmapStorage& s : cold) {
    if (s.keyframe) s.keyframe->compact();
    if (!s.volume) continue;
    const bool resident = s.volume->state() == map::VolumeHandle::State::Resident;
    if (resident) largest_volume_ = std::max(largest_volume_, s.volume->memory_bytes());
    if (s.volume->compact() && resident) ++compactions_;  // a pinned one is freed when its readers let go
  }
  release_free_memory();
  if (config_.budget_mb <= 0.0 || !error_.empty()) return;
  double over = over_budget_bytes();
  for (const SubmapStorage& s : cold) {  // oldest first
    if (over <= 0.0) break;
    try {
      if (s.volume && s.volume->state() == map::VolumeHandle::State::Compact) {
        const double bytes = static_cast<double>(s.volume->memory_bytes());
        if (s.volume->spill(spill_path("submap"))) ++spills_, over -= bytes;
      }
      if (s.keyframe && s.keyframe->state() == KeyframeImages::State::Compact) {
        over -= static_cast<double>(s.keyframe->memory_bytes());
        s.keyframe->spill(spill_path("keyframe"));
      }
    } catch (const InputError& e) {
      error_ = e.what();  // the others stay compact in memory
      break;
    }
  }
  release_free_memory();
  if (error_.empty() && !has_compact(cold) && over_budget_bytes() > 0.0) ++short_of_budget_;
}

double MapMemory::over_budget_bytes() const {
  // Room for what may run at once around a sub-map change, each holding up to twice the largest volume:
  // the back-end decoding a sub-map for a loop check and the relocalisation task decoding another (the
  // volume and its raw payload), and this task encoding one (the raw payload and the compressed bytes).
  // The measurements behind it: docs/records/map_storage.md, "Bounded memory".
  const double headroom = 6.0 * static_cast<double>(largest_volume_);
  return static_cast<double>(current_rss_bytes()) + headroom - config_.budget_mb * 1024.0 * 1024.0;
}

bool MapMemory::should_spill(const std::vector<SubmapStorage>& submaps) const {
  if (!config_.compact || config_.budget_mb <= 0.0 || !ready(task_) || !error_.empty()) return false;
  return over_budget_bytes() > 0.0 && has_compact(submaps);
}

std::string MapMemory::spill_path(const std::string& name) {
  if (folder_.empty()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path parent =
        config_.spill_folder.empty() ? fs::temp_directory_path(ec) : fs::path(config_.spill_folder);
    // A folder of this run's own inside it, removed whole at the end (never the user's files).
    const fs::path folder = parent / ("fdslam-spill-" + std::to_string(getpid()) + "-" +
                                      std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    fs::create_directories(folder, ec);
    if (ec)
      throw InputError(folder.string() + ": cannot create the folder for spilled sub-maps (" + ec.message() +
                       "; map_memory.spill_folder)");
    folder_ = folder.string();
  }
  return folder_ + "/" + name + "_" + std::to_string(spill_counter_++) + ".bin";
}

MapMemoryReport MapMemory::report(const std::vector<SubmapStorage>& submaps) const {
  MapMemoryReport r;
  for (const SubmapStorage& s : submaps) {
    if (!s.volume) continue;
    switch (s.volume->state()) {
      case map::VolumeHandle::State::Resident:
        ++r.resident;
        break;
      case map::VolumeHandle::State::Compact:
        ++r.compact;
        break;
      case map::VolumeHandle::State::OnDisk:
        ++r.on_disk;
        break;
    }
  }
  if (ready(task_)) {  // the task's counters are its own while it runs
    r.compactions = compactions_;
    r.spills = spills_;
    r.short_of_budget = short_of_budget_;
    r.error = error_;
  }
  return r;
}

}  // namespace fdslam::pipeline
