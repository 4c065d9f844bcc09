#include "fdslam/pipeline/config.hpp"

#include <string>

#include "fdslam/core/error.hpp"

namespace fdslam::pipeline {

void PipelineConfig::validate() const {
  tsdf.validate("pipeline.tsdf");  // before a run writes anything, not at its first sub-map
  tracker.validate();
  backend.validate();  // also without the back-end: a bad value is an error where it is written
  loops.validate();
  recovery.validate();
  wide_search.validate();
  relocalisation.validate();
  verification.validate();
  place_recognition.validate();
  map_memory.validate();
  if (model_downscale != 1 && model_downscale != 2 && model_downscale != 4)
    throw InputError("pipeline.model_downscale must be 1, 2 or 4 (got " + std::to_string(model_downscale) +
                     ")");
  if (model_refresh.max_frames < 1)
    throw InputError("pipeline.model_refresh.max_frames must be >= 1 (got " +
                     std::to_string(model_refresh.max_frames) + ")");
  if (!(model_refresh.max_translation >= 0.0) || !(model_refresh.max_rotation_deg >= 0.0))
    throw InputError("pipeline.model_refresh.max_translation and max_rotation_deg must be >= 0");
  if (!(submaps.max_translation > 0.0) || !(submaps.max_rotation_deg > 0.0))
    throw InputError("submaps.max_translation and submaps.max_rotation_deg must be positive");
  if (submaps.handover_frames < 0)
    throw InputError("submaps.handover_frames must be >= 0 (got " + std::to_string(submaps.handover_frames) +
                     ")");
  if (!(submaps.handover_min_coverage >= 0.0 && submaps.handover_min_coverage <= 1.0))
    throw InputError("submaps.handover_min_coverage must be in [0, 1] (got " +
                     std::to_string(submaps.handover_min_coverage) + ")");
}

}  // namespace fdslam::pipeline
