#pragma once
// The one concrete Dataset behind every layout: the layout readers index their files into FrameRecords when
// opened, and IndexedDataset loads the images lazily.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/io/dataset.hpp"

namespace fdslam::io {

/// One frame's files, as indexed when a data set is opened.
struct FrameRecord {
  double timestamp = 0.0;              ///< seconds
  std::string colour_path;             ///< full path
  std::string depth_path;              ///< full path
  std::optional<Pose> T_world_camera;  ///< ground truth, when the data set has it for this frame
};

/// Everything a layout reader found.
struct IndexedDatasetSpec {
  Layout layout = Layout::Tum;
  std::string root;
  std::vector<FrameRecord> frames;  ///< at least one
  /// Intrinsics of the layout (or read from its files); width/height are replaced by the first depth image's.
  PinholeCamera camera;
  std::string camera_source;      ///< where `camera` came from, for messages
  Distortion distortion;          ///< removed from colour and depth on load (see Undistorter)
  double depth_correction = 1.0;  ///< every depth value is multiplied by this
  /// The camera is a calibration for its width x height (a preset): images of another size are an error.
  bool camera_fixes_size = false;
  double depth_scale = 5000.0;
  /// Resize colour to the depth resolution (cv::INTER_AREA) instead of rejecting a size mismatch (ScanNet).
  bool resize_colour_to_depth = false;
  /// See Dataset::colour_registered.
  bool colour_registered = true;
  std::vector<std::string> warnings;  ///< see Dataset::warnings
};

/// Applies the user's overrides (DatasetConfig::intrinsics, depth_scale, colour_registered, distortion,
/// depth_correction) to the spec, reads the first depth image to fix the image size, validates the camera
/// and returns the data set. Throws InputError for an invalid override (non-finite or non-positive depth
/// scale or correction, bad intrinsics or distortion) or an unreadable first depth image (naming it).
std::unique_ptr<Dataset> make_indexed_dataset(IndexedDatasetSpec spec, const DatasetConfig& config);

/// Checks DatasetConfig values every layout uses; throws InputError naming the option.
void validate_config(const DatasetConfig& config);

/// Throws InputError "`context`: image file `path` not found" unless `path` is a regular file.
void require_image_file(const std::string& path, const std::string& context);

}  // namespace fdslam::io
