#include "fdslam/pipeline/frame_record.hpp"

namespace fdslam::pipeline {

void keep_figures(const odometry::TrackingResult& result, FrameRecord& record) {
  record.inliers = result.inliers;
  record.inlier_fraction = result.inlier_fraction;
  record.overlap_agreement = result.overlap_agreement;
  record.widened_normal_gate = result.widened_normal_gate;
  record.photometric_gain = result.photometric_gain;
  record.iterations = result.iterations;
}

}  // namespace fdslam::pipeline
