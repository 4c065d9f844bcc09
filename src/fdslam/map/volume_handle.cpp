#include "fdslam/map/volume_handle.hpp"

#include <cassert>
#include <filesystem>

#include "fdslam/io/binary_file.hpp"

namespace fdslam::map {

VolumeHandle::VolumeHandle(TsdfVolume volume, VolumeCodecConfig codec)
    : codec_(codec), config_(volume.config()), volume_(std::make_shared<TsdfVolume>(std::move(volume))) {}

VolumeHandle::~VolumeHandle() {
  if (file_.empty()) return;
  std::error_code ec;
  std::filesystem::remove(file_, ec);  // the handle's own copy; nothing to report if it is gone
}

void VolumeHandle::make_resident() const {
  if (volume_) return;
  if (!bytes_.empty()) {
    volume_ =
        std::make_shared<TsdfVolume>(decode_volume(bytes_.data(), bytes_.size(), "compact volume", config_));
    return;
  }
  assert(file_current_ && "a volume handle with no copy of its volume");
  const std::vector<std::uint8_t> bytes = io::read_binary_file(file_);
  volume_ = std::make_shared<TsdfVolume>(decode_volume(bytes.data(), bytes.size(), file_, config_));
}

std::shared_ptr<const TsdfVolume> VolumeHandle::pin() const {
  const std::lock_guard lock(mutex_);
  make_resident();
  return volume_;
}

TsdfVolume& VolumeHandle::writable() {
  const std::lock_guard lock(mutex_);
  make_resident();
  std::vector<std::uint8_t>().swap(bytes_);  // stale (swap: `= {}` would keep the capacity)
  file_current_ = false;
  return *volume_;
}

bool VolumeHandle::compact() {
  const std::lock_guard lock(mutex_);
  if (!volume_) return true;
  // Copies of a pin() result are made from one that exists (or under this lock): a count of 1 means none.
  if (volume_.use_count() > 1) return false;
  if (bytes_.empty() && !file_current_) bytes_ = encode_volume(*volume_, codec_);
  volume_.reset();
  return true;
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

VolumeHandle::State VolumeHandle::state() const {
  const std::lock_guard lock(mutex_);
  return volume_ ? State::Resident : !bytes_.empty() ? State::Compact : State::OnDisk;
}

std::size_t VolumeHandle::memory_bytes() const {
  const std::lock_guard lock(mutex_);
  return (volume_ ? volume_->memory_bytes() : 0) + bytes_.capacity();
}

}  // namespace fdslam::map
