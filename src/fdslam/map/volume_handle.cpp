#include "fdslam/map/volume_handle.hpp"

#include <cassert>
#include <filesystem>

#include "fdslam/io/binary_file.hpp"

namespace fdslam::map {

VolumeHandle::VolumeHandle(TsdfVolume volume, VolumeCodecConfig codec)
    : codec_(codec), config_(volume.config()), volume_(std::make_shared<TsdfVolume>(std::move(volume))) {}

VolumeHandle::VolumeHandle(std::vector<std::uint8_t> bytes, const std::string& what, const TsdfConfig& config,
                           VolumeCodecConfig codec)
    : codec_(codec), config_(config), what_(what), bytes_(std::move(bytes)), cold_(true) {
  assert(!bytes_.empty() && "a volume handle on no bytes");
}

VolumeHandle::~VolumeHandle() {
  assert(pins_ == 0 && "a volume handle destroyed while pinned");
  if (file_.empty()) return;
  std::error_code ec;
  std::filesystem::remove(file_, ec);  // the handle's own copy; nothing to report if it is gone
}

void VolumeHandle::make_resident() const {
  if (volume_) return;
  if (!bytes_.empty()) {
    const std::string what = what_.empty() ? "compact volume" : what_;
    volume_ = std::make_shared<TsdfVolume>(decode_volume(bytes_.data(), bytes_.size(), what, config_));
    return;
  }
  assert(file_current_ && "a volume handle with no copy of its volume");
  const std::vector<std::uint8_t> bytes = io::read_binary_file(file_);
  volume_ = std::make_shared<TsdfVolume>(decode_volume(bytes.data(), bytes.size(), file_, config_));
}

std::shared_ptr<const TsdfVolume> VolumeHandle::pin() const {
  const std::lock_guard lock(mutex_);
  make_resident();
  ++pins_;
  // The deleter keeps the volume alive until unpin() has decided whether the handle keeps it.
  return std::shared_ptr<const TsdfVolume>(volume_.get(), [this, keep = volume_](const TsdfVolume*) mutable {
    unpin();
    keep.reset();
  });
}

void VolumeHandle::unpin() const {
  const std::lock_guard lock(mutex_);
  assert(pins_ > 0);
  if (--pins_ == 0 && cold_) free_if_unpinned();
}

bool VolumeHandle::free_if_unpinned() const {
  if (pins_ > 0) return false;
  if (bytes_.empty() && !file_current_) return false;  // no copy to come back from (not encoded yet)
  volume_.reset();
  return true;
}

TsdfVolume& VolumeHandle::writable() {
  const std::lock_guard lock(mutex_);
  make_resident();
  std::vector<std::uint8_t>().swap(bytes_);  // stale (swap: `= {}` would keep the capacity)
  file_current_ = false;
  cold_ = false;
  ++version_;
  return *volume_;
}

bool VolumeHandle::compact() {
  std::shared_ptr<const TsdfVolume> volume;
  std::uint64_t version = 0;
  {
    const std::lock_guard lock(mutex_);
    cold_ = true;
    if (!volume_) return true;
    if (!bytes_.empty() || file_current_) return free_if_unpinned();
    volume = volume_;
    version = version_;
  }
  std::vector<std::uint8_t> bytes = encode_volume(*volume, codec_);  // readers go on meanwhile
  volume.reset();
  const std::lock_guard lock(mutex_);
  if (version != version_) return false;  // written meanwhile: the handle is warm again
  if (bytes_.empty() && !file_current_) bytes_ = std::move(bytes);
  return free_if_unpinned();
}

bool VolumeHandle::spill(const std::string& path) {
  if (!compact()) return false;
  const std::lock_guard lock(mutex_);
  if (volume_) return false;        // pinned again in between
  if (bytes_.empty()) return true;  // on disk already
  io::write_binary_file_atomically(path, bytes_);
  if (!file_.empty() && file_ != path) {
    std::error_code ec;
    std::filesystem::remove(file_, ec);
  }
  file_ = path;
  file_current_ = true;
  std::vector<std::uint8_t>().swap(bytes_);
  return true;
}

void VolumeHandle::keep_resident() {
  const std::lock_guard lock(mutex_);
  cold_ = false;
}

VolumeHandle::State VolumeHandle::state() const {
  const std::lock_guard lock(mutex_);
  return volume_ ? State::Resident : !bytes_.empty() ? State::Compact : State::OnDisk;
}

bool VolumeHandle::cold() const {
  const std::lock_guard lock(mutex_);
  return cold_;
}

std::size_t VolumeHandle::memory_bytes() const {
  const std::lock_guard lock(mutex_);
  return (volume_ ? volume_->memory_bytes() : 0) + bytes_.capacity();
}

}  // namespace fdslam::map
