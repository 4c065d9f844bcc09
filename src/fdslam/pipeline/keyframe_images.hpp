#pragma once
// A sub-map's keyframe images (colour and depth at the camera's resolution, ~2 MB at 640x480), kept
// compact in memory or on disk while the sub-map is cold, like its volume (map/volume_handle.hpp): the
// map's memory must not grow by a keyframe per sub-map however long the run (docs/records/map_storage.md).
// The compact form is lossless: zstd over the images' byte planes, with zstd's checksum.
//
// Old keyframes are read rarely (a loop's verification the other way, relocalisation's ORB features,
// saving the map), so a cold keyframe is decoded for each read and not kept.
//
// Thread-safety: every member may be called from any thread.
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace fdslam::pipeline {

class KeyframeImages {
 public:
  enum class State { Resident, Compact, OnDisk };
  struct Images {
    cv::Mat colour;  ///< CV_8UC3 RGB (may be empty)
    cv::Mat depth;   ///< CV_32FC1 metres (may be empty)
  };

  /// Holds the images resident; they must not be modified afterwards (readers share their pixels).
  KeyframeImages(cv::Mat colour, cv::Mat depth);
  ~KeyframeImages();  ///< removes its spilled file
  KeyframeImages(const KeyframeImages&) = delete;
  KeyframeImages& operator=(const KeyframeImages&) = delete;

  /// The images: the resident ones (shared pixels: read only), else decoded from memory or the file.
  /// Throws InputError naming the file when a spilled copy cannot be read back.
  Images get() const;
  /// Encodes the images into memory and frees them; nothing to do when compact or on disk already.
  void compact();
  /// compact(), then the bytes into `path` (through a temporary and a rename) and out of memory; nothing
  /// to do when on disk already. Throws InputError naming the file when it cannot be written.
  void spill(const std::string& path);

  State state() const;
  std::size_t memory_bytes() const;  ///< the resident images' pixels, or the compact bytes

 private:
  mutable std::mutex mutex_;
  Images images_;                    // resident (empty Mats otherwise)
  bool resident_ = true;             // images_ holds them (both may be empty images)
  std::vector<std::uint8_t> bytes_;  // compact copy
  std::string file_;                 // spilled copy ("" none)
};

/// The compact form (exposed for tests): a header with each image's size and type, then one zstd frame
/// over the images' byte planes (byte b of every pixel, then byte b+1, ...: depth's high bytes compress).
std::vector<std::uint8_t> encode_keyframe_images(const KeyframeImages::Images& images);
/// The inverse; throws InputError naming `what` when the bytes are not such images or are corrupted.
KeyframeImages::Images decode_keyframe_images(const std::uint8_t* data, std::size_t size,
                                              const std::string& what);

}  // namespace fdslam::pipeline
