#pragma once
// The settings of the relocalisation benchmark's methods (fdslam bench reloc), one struct per part.
#include "fdslam/features/orb_features.hpp"
#include "fdslam/fpfh/fpfh.hpp"
#include "fdslam/registration/keypoints.hpp"
#include "fdslam/registration/ransac.hpp"

namespace fdslam::eval {

struct PlaceConfig {
  registration::RansacConfig ransac;      ///< absolute orientation on the matches (the same for every method)
  registration::MatchConfig match;        ///< descriptor matching
  features::OrbConfig orb;  ///< the ORB baseline
  registration::FpfhConfig fpfh;          ///< the FPFH baseline
};

}  // namespace fdslam::eval
