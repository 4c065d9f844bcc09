#pragma once
// Published calibrations of the cameras that recorded the common RGB-D benchmarks, and the choice of one
// for a data set by its name.
#include <optional>
#include <string>

#include "fdslam/core/camera.hpp"

namespace fdslam::io {

/// What the reader assumes about the camera. Auto: the data set's camera file if it has one, else the TUM
/// preset that its folder name names ("freiburg1" / "fr1" ...), else the layout's default. None: the camera
/// file or the layout's default, never a preset (fdslam's behaviour before presets). TumFr1..3: that preset
/// whatever the files say.
enum class CameraPreset { Auto, None, TumFr1, TumFr2, TumFr3 };
std::string to_string(CameraPreset preset);  ///< "auto", "none", "tum-fr1", "tum-fr2", "tum-fr3"
/// The inverse of to_string; throws InputError listing the names for anything else.
CameraPreset parse_camera_preset(const std::string& name);

/// A camera as a reader applies it: intrinsics of the undistorted images, the distortion removed on load and
/// a factor every depth value is multiplied by.
struct CameraModel {
  PinholeCamera camera;
  Distortion distortion;
  double depth_correction = 1.0;
  std::string name;  ///< for messages
};

/// TUM RGB-D's published calibration of the colour camera of freiburg1, 2 or 3 (640x480; TUM registers depth
/// to it): fr1 fx 517.3 fy 516.5 cx 318.6 cy 255.3, d 0.2624 -0.9531 -0.0054 0.0026 1.1633; fr2 520.9 521.0
/// 325.1 249.7, d 0.2312 -0.7849 -0.0033 -0.0001 0.9172; fr3 535.4 539.2 320.1 247.6 without distortion (its
/// images are undistorted already). Depth correction 1 (TUM publishes 1.035 for fr1, left out:
/// docs/records/camera.md; DatasetConfig::depth_correction sets it). `preset` must be TumFr1..3.
CameraModel tum_camera(CameraPreset preset);

/// The TUM camera that a folder's last path component names ("freiburg1", "fr1", "freiburg_1" ..., in any
/// case), or nullopt.
std::optional<CameraPreset> tum_camera_in_name(const std::string& folder);

}  // namespace fdslam::io
