#include "fdslam/pipeline/dataset_fit.hpp"

namespace fdslam::pipeline {

DatasetFit fit_to_dataset(PipelineConfig config, const io::Dataset& dataset) {
  DatasetFit fit{std::move(config), {}, {}};
  odometry::TrackerConfig& tracker = fit.config.tracker;
  if (dataset.colour_registered() || tracker.photometric_weight == 0.0) return fit;
  if (tracker.geometric_weight == 0.0) {
    fit.warning = dataset.root() + ": colour is not registered to depth, but tracking is photometric only";
    return fit;
  }
  fit.info =
      dataset.root() + ": colour is not registered to depth (" + io::to_string(dataset.layout()) +
      " layout); tracking without the photometric term (set dataset.colour_registered: true to keep it)";
  tracker.photometric_weight = 0.0;
  return fit;
}

}  // namespace fdslam::pipeline
