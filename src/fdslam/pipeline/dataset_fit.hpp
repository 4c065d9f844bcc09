#pragma once
// The pipeline config a data set calls for: what its data cannot support is switched off, and said.
#include <string>

#include "fdslam/io/dataset.hpp"
#include "fdslam/pipeline/system.hpp"

namespace fdslam::pipeline {

/// A config fitted to a data set, with what the fit did (for the caller to log).
struct DatasetFit {
  PipelineConfig config;
  std::string info;     ///< what was changed and why ("" when nothing was)
  std::string warning;  ///< a setting the data set cannot serve well, left as asked ("" when none)
};

/// `config` for `dataset`. The photometric term compares colour at pixels found through depth, so with colour
/// not registered to depth (7-Scenes, ScanNet) it pulls the pose toward the misregistration: tracking is then
/// geometric only (docs/records/defaults.md has the measurement), unless it is photometric only, which is
/// kept and warned of. `dataset.colour_registered: true` keeps the term.
DatasetFit fit_to_dataset(PipelineConfig config, const io::Dataset& dataset);

}  // namespace fdslam::pipeline
