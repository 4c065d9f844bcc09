#pragma once
// The application's configuration: every module's Config, filled from defaults, then a YAML file, then
// command-line flags. Only the app layer reads files and flags.
#include <string>

#include "fdslam/place_eval/fragment_dataset.hpp"
#include "fdslam/eval/reconstruction_error.hpp"
#include "fdslam/eval/reloc_protocol.hpp"
#include "fdslam/eval/trajectory_error.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/pipeline/system.hpp"
#include "fdslam/place_eval/place_config.hpp"
#include "fdslam/training/training.hpp"
#include "fdslam/sim/synth_config.hpp"

namespace fdslam::app {

struct AppConfig {
  io::DatasetConfig dataset;
  pipeline::PipelineConfig pipeline;
  sim::SynthConfig synth;
  eval::PlaceConfig place;
  place::TrainConfig train;  ///< fdslam train
  eval::FragmentConfig
      fragments;  ///< fdslam dataset (its TSDF is pipeline.tsdf, its overlaps eval.reloc.covisibility)
  eval::AteConfig ate;
  eval::RpeConfig rpe;
  eval::ReconstructionConfig recon;
  eval::RelocProtocol reloc;
};

/// Reads a YAML config file over the defaults. Unknown keys and values of the wrong type are errors
/// (InputError naming the file and key), so a typo never goes unnoticed.
AppConfig load_config(const std::string& path);
/// Parses YAML text over `base`; `source` names it in messages.
AppConfig parse_config(const std::string& yaml, const std::string& source, AppConfig base = {});
/// The resolved configuration as YAML (readable back by load_config).
std::string to_yaml(const AppConfig& config);

/// Parses "fx,fy,cx,cy" (commas or spaces). Throws InputError otherwise.
PinholeCamera parse_intrinsics(const std::string& text);
/// "k1,k2,p1,p2,k3" (commas or spaces) -> Distortion; throws InputError naming the text.
Distortion parse_distortion(const std::string& text);

}  // namespace fdslam::app
