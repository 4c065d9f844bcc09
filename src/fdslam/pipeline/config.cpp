#include "fdslam/pipeline/config.hpp"

#include "fdslam/pipeline/pipeline_fields.hpp"

namespace fdslam::pipeline {

void PipelineConfig::validate() const {
  // Every section, also those a run may not use (a bad value is an error where it is written), and when the
  // System is made: before a run writes anything.
  validate_fields("pipeline", *this);
}

}  // namespace fdslam::pipeline
