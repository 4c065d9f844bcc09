#pragma once
// Whether two RGB-D frames see the same surface: the co-visibility test of the relocalisation benchmark and
// of the place-recognition training pairs (FD-SLAM's protocol).
#include <string>

#include <opencv2/core.hpp>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/types.hpp"

namespace fdslam::eval {

struct CovisibilityConfig {
  double alpha = 0.4;             ///< share view when at least alpha * M reference points are seen again
  double depth_tolerance = 0.05;  ///< m; |warped depth - reference depth| below this counts as the same point
  int cell = 4;                   ///< px; reference points are the valid pixels on a grid of this step

  /// Throws InputError naming `what` and the field for values that cannot work.
  void validate(const std::string& what) const;
};

/// Result of warping a source frame into a reference frame.
struct Covisibility {
  long reference_points = 0;  ///< M: grid pixels where the reference depth is valid
  long agreeing_points = 0;   ///< of those, pixels where the warped source depth agrees within tolerance
  double fraction() const { return reference_points > 0 ? double(agreeing_points) / reference_points : 0.0; }
  bool shares_view(double alpha) const {
    return reference_points > 0 && agreeing_points >= alpha * reference_points;
  }
};

/// Warps every valid source pixel into the reference camera with T_reference_source, keeps the nearest
/// warped depth per pixel (a depth buffer: nearest wins, so occluded source points do not count), and
/// compares the reference depth on a grid of step config.cell with the buffer within one pixel. Depth images
/// are CV_32FC1 metres (0 = invalid) of the camera's size; both frames use `camera`. Throws InputError for
/// images of the wrong type or size.
Covisibility covisibility(const cv::Mat& depth_reference, const cv::Mat& depth_source,
                          const PinholeCamera& camera, const Pose& T_reference_source,
                          const CovisibilityConfig& config = {});

}  // namespace fdslam::eval
