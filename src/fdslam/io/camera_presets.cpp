#include "fdslam/io/camera_presets.hpp"

#include <algorithm>
#include <cassert>
#include <cctype>
#include <filesystem>
#include <regex>

#include "fdslam/core/error.hpp"
#include "fdslam/core/name_table.hpp"

namespace fdslam::io {

namespace {
constexpr NameTable<CameraPreset, 5> kPresetNames{{{CameraPreset::Auto, "auto"},
                                                   {CameraPreset::None, "none"},
                                                   {CameraPreset::TumFr1, "tum-fr1"},
                                                   {CameraPreset::TumFr2, "tum-fr2"},
                                                   {CameraPreset::TumFr3, "tum-fr3"}}};
}  // namespace

std::string to_string(CameraPreset preset) {
  return name_of(kPresetNames, preset);
}

CameraPreset parse_camera_preset(const std::string& name) {
  return value_of(kPresetNames, name, "camera preset");
}

CameraModel tum_camera(CameraPreset preset) {
  // TUM RGB-D, "Intrinsic Camera Calibration of the Kinect" (the colour cameras; d0..d4 = k1 k2 p1 p2 k3).
  switch (preset) {
    case CameraPreset::TumFr1:
      // TUM's published depth correction 1.035 is left out (docs/records/camera.md).
      return {{640, 480, 517.3, 516.5, 318.6, 255.3},
              {0.2624, -0.9531, -0.0054, 0.0026, 1.1633},
              1.0,
              "TUM freiburg1"};
    case CameraPreset::TumFr2:
      return {{640, 480, 520.9, 521.0, 325.1, 249.7},
              {0.2312, -0.7849, -0.0033, -0.0001, 0.9172},
              1.0,
              "TUM freiburg2"};
    case CameraPreset::TumFr3:
      return {{640, 480, 535.4, 539.2, 320.1, 247.6}, {}, 1.0, "TUM freiburg3"};
    default:
      break;
  }
  assert(false && "tum_camera: not a TUM preset");
  return {};
}

std::optional<CameraPreset> tum_camera_in_name(const std::string& folder) {
  std::string name = std::filesystem::path(folder).lexically_normal().filename().string();
  if (name.empty() || name == ".")
    name = std::filesystem::path(folder).lexically_normal().parent_path().filename();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  // "freiburg1", "freiburg_1", "fr1" as a word of its own ("tum_fr1_rpy", "rgbd_dataset_freiburg1_xyz").
  static const std::regex pattern("(^|[^a-z0-9])(freiburg|fr)[_-]?([123])([^0-9]|$)");
  std::smatch m;
  if (!std::regex_search(name, m, pattern)) return std::nullopt;
  const char n = m[3].str()[0];
  return n == '1' ? CameraPreset::TumFr1 : n == '2' ? CameraPreset::TumFr2 : CameraPreset::TumFr3;
}

}  // namespace fdslam::io
