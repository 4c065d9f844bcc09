#pragma once
// RGB-D data-set readers behind one interface, with auto-detection of the folder layout.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/rgbd_frame.hpp"
#include "fdslam/io/camera_presets.hpp"

namespace fdslam::io {

enum class Layout { Auto, Tum, IclNuim, SevenScenes, ScanNet };

std::string to_string(Layout layout);
/// "auto", "tum", "icl", "7scenes", "scannet"; throws InputError for anything else.
Layout parse_layout(const std::string& name);

/// Options a user may override (the app fills them from flags / config).
struct DatasetConfig {
  Layout layout = Layout::Auto;
  /// Overrides the layout's intrinsics (image size is always read from the images).
  std::optional<PinholeCamera> intrinsics;
  /// Which camera calibration the reader assumes (see CameraPreset; TUM layouts only, others ignore it).
  CameraPreset camera_preset = CameraPreset::Auto;
  /// Overrides the lens distortion removed from the images on load (all zero: none).
  std::optional<Distortion> distortion;
  /// Overrides the factor every depth value is multiplied by (TUM fr1's preset: 1.035).
  std::optional<double> depth_correction;
  /// Raw depth units per metre (TUM / ICL-NUIM 5000, 7-Scenes / ScanNet 1000); overrides the layout's.
  std::optional<double> depth_scale;
  /// TUM association window in seconds (TUM's associate.py: 0.02).
  double max_time_difference = 0.02;
  /// Whether the colour image is registered to the depth image (same pixel, same ray); overrides the
  /// layout's (TUM / ICL-NUIM: registered; 7-Scenes and ScanNet: not, their colour comes from a second,
  /// uncalibrated or merely resized camera).
  std::optional<bool> colour_registered;
};

/// A sequence of RGB-D frames. Implementations index their files when opened (so layout errors show at
/// once) and load images lazily in `frame()`. Thread-safety: `frame()` is const and may be called
/// concurrently from several threads.
class Dataset {
 public:
  virtual ~Dataset() = default;
  virtual Layout layout() const = 0;
  virtual std::size_t size() const = 0;
  /// Camera of the depth image as frame() returns it (colour is registered to it or resized to its
  /// resolution): a pinhole camera, the lens distortion already removed.
  virtual PinholeCamera camera() const = 0;
  /// The lens distortion frame() removes from the images (none by default).
  virtual Distortion distortion() const { return {}; }
  /// The factor frame() multiplies every depth value by (after depth_scale).
  virtual double depth_correction() const { return 1.0; }
  /// Where the camera came from (a file, a preset and why, a default), for messages.
  virtual std::string camera_source() const { return ""; }
  virtual double depth_scale() const = 0;
  /// True when at least one frame has a ground-truth pose.
  virtual bool has_ground_truth() const = 0;
  /// True when colour pixel (u, v) sees the same point as depth pixel (u, v). When false, colour is only
  /// roughly aligned, and terms comparing colour across frames at depth-derived pixels are biased.
  virtual bool colour_registered() const { return true; }
  /// Loads frame i (0 <= i < size()). Throws InputError naming the file for a missing or corrupt image,
  /// colour and depth of different sizes, a depth image whose size differs from the first frame's, or a
  /// malformed pose (the built-in readers check poses when opened already). A frame with no valid depth
  /// at all (a blank frame) is legal and returned as it is: the caller decides whether to skip it.
  virtual RgbdFrame frame(std::size_t i) const = 0;
  /// Timestamp of frame i in seconds, without loading its images (added for evaluation; the readers
  /// override it, the default loads the frame).
  virtual double timestamp(std::size_t i) const { return frame(i).timestamp; }
  /// Ground-truth T_world_camera of frame i (nullopt when the data set has none for it), without loading
  /// its images (added for evaluation; the readers override it, the default loads the frame).
  virtual std::optional<Pose> ground_truth(std::size_t i) const { return frame(i).T_world_camera; }
  /// The folder it was opened from.
  virtual std::string root() const = 0;
  /// What the reader found odd but not fatal, one sentence each naming the file (e.g. a ground-truth file
  /// that matches no frame); the CLI prints them.
  virtual std::vector<std::string> warnings() const { return {}; }
};

/// Detects the layout of `folder` (unless config.layout says it) and opens it.
/// Throws InputError naming the folder when no known layout is found.
std::unique_ptr<Dataset> open_dataset(const std::string& folder, const DatasetConfig& config = {});

/// The layout `folder` looks like, or Layout::Auto when none matches.
Layout detect_layout(const std::string& folder);

}  // namespace fdslam::io
