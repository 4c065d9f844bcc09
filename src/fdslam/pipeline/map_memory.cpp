#include "fdslam/pipeline/map_memory.hpp"

#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "fdslam/core/error.hpp"

namespace fdslam::pipeline {

namespace {

/// Gives freed pages back to the system: fdslam's main keeps freed memory for reuse (mallopt), so
/// without this a compacted volume's pages would stay in the resident set.
void release_free_memory() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

bool ready(const std::future<void>& f) {
  return !f.valid() || f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}

}  // namespace

void MapMemoryConfig::validate() const {
  if (!std::isfinite(budget_mb) || budget_mb < 0.0)
    throw InputError("map_memory.budget_mb must be >= 0 (0: never spill to disk)");
  if (keep_recent < 0) throw InputError("map_memory.keep_recent must be >= 0");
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

bool MapMemory::update(const std::vector<std::shared_ptr<map::VolumeHandle>>& volumes,
                       const std::vector<bool>& warm) {
  if (!config_.compact) return true;
  // Warm at once, even while the task runs: a sub-map the tracker now reads is decoded once and kept.
  std::vector<std::shared_ptr<map::VolumeHandle>> cold;
  for (std::size_t i = 0; i < volumes.size(); ++i) {
    if (!volumes[i]) continue;
    if (i < warm.size() && warm[i])
      volumes[i]->keep_resident();
    else
      cold.push_back(volumes[i]);
  }
  if (!ready(task_)) return false;
  wait();
  if (cold.empty()) return true;
  task_ = std::async(std::launch::async, [this, cold = std::move(cold)]() mutable { run(std::move(cold)); });
  return true;
}

void MapMemory::run(std::vector<std::shared_ptr<map::VolumeHandle>> cold) {
  for (const auto& v : cold) {
    const bool resident = v->state() == map::VolumeHandle::State::Resident;
    if (resident) largest_volume_ = std::max(largest_volume_, v->memory_bytes());
    if (v->compact() && resident) ++compactions_;  // a pinned one is freed when its readers let go
  }
  release_free_memory();
  if (config_.budget_mb <= 0.0 || !error_.empty()) return;
  const double budget = config_.budget_mb * 1024.0 * 1024.0;
  double over = static_cast<double>(current_rss_bytes()) + headroom_bytes() - budget;
  for (const auto& v : cold) {  // oldest first
    if (over <= 0.0) break;
    if (v->state() != map::VolumeHandle::State::Compact) continue;
    const double bytes = static_cast<double>(v->memory_bytes());
    try {
      if (v->spill(spill_path())) ++spills_, over -= bytes;
    } catch (const InputError& e) {
      error_ = e.what();  // the others stay compact in memory
      break;
    }
  }
  release_free_memory();
}

double MapMemory::headroom_bytes() const {
  // A reader decodes a sub-map into its volume from its raw payload, both in memory at once.
  return 2.0 * static_cast<double>(largest_volume_);
}

bool MapMemory::should_spill(const std::vector<std::shared_ptr<map::VolumeHandle>>& volumes) const {
  if (!config_.compact || config_.budget_mb <= 0.0 || !ready(task_) || !error_.empty()) return false;
  const double budget = config_.budget_mb * 1024.0 * 1024.0;
  if (static_cast<double>(current_rss_bytes()) + headroom_bytes() <= budget) return false;
  return std::any_of(volumes.begin(), volumes.end(),
                     [](const auto& v) { return v && v->state() == map::VolumeHandle::State::Compact; });
}

std::string MapMemory::spill_path() {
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
  return folder_ + "/submap_" + std::to_string(spill_counter_++) + ".tsdf";
}

MapMemoryReport MapMemory::report(const std::vector<std::shared_ptr<map::VolumeHandle>>& volumes) const {
  MapMemoryReport r;
  for (const auto& v : volumes) {
    if (!v) continue;
    switch (v->state()) {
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
    r.error = error_;
  }
  return r;
}

}  // namespace fdslam::pipeline
