#pragma once
// Plausibility checks of a data set's camera and depth before a run: values no RGB-D camera
// produces get a warning with the likely fix, and settings whose map memory would explode are refused
// instead of hanging.
#include <cstddef>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fdslam/core/camera.hpp"
#include "fdslam/map/tsdf_config.hpp"

namespace fdslam::session {

/// What the checks look at: the camera and the depth (m) of the frames scanned.
struct SensorSample {
  PinholeCamera camera;
  double depth_scale = 5000.0;  ///< raw units per metre, as read
  double median_depth = 0.0;    ///< m, over the valid depth of the frames scanned
};

/// Warnings (one sentence each, with the number and the likely fix) for a median depth outside what RGB-D
/// cameras see (0.5-8 m; with the depth scale that would bring it in range), a horizontal field of view
/// outside 30-130 degrees, and a principal point more than 20 % of the image from its centre.
std::vector<std::string> plausibility_warnings(const SensorSample& sample);

/// The median of the valid (> 0, finite) depth of `depth` (CV_32FC1, m); 0 when none.
double median_valid_depth(const cv::Mat& depth);

/// Bytes of TSDF blocks that integrating `depth` (CV_32FC1, m) seen by `camera` would allocate: the area
/// the pixels cover (z / fx by z / fy each) over a block face, times the blocks the 2 x truncation band
/// spans along a ray. An estimate (oblique surfaces cover more), good to the order of magnitude.
double estimated_frame_map_bytes(const cv::Mat& depth, const PinholeCamera& camera,
                                 const map::TsdfConfig& tsdf);

/// Throws InputError when estimated_frame_map_bytes exceeds `limit_bytes`, naming the estimate and the
/// settings to check (`what`: the frame's file).
void refuse_exploding_map(const cv::Mat& depth, const PinholeCamera& camera, const map::TsdfConfig& tsdf,
                          double limit_bytes, const std::string& what);

/// A quarter of the machine's physical memory (bytes): the default map-memory limit of a run, leaving room
/// for the frames, the back-end and the mesh of a run stopped there.
double default_max_map_memory();

}  // namespace fdslam::session
