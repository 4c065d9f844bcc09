#pragma once
// The place-recognition layer's settings, one struct per part.
#include "fdslam/features/orb_features.hpp"
#include "fdslam/place/baselines.hpp"
#include "fdslam/place/keypoints.hpp"
#include "fdslam/place/ransac.hpp"

namespace fdslam::place {

struct PlaceConfig {
  RansacConfig ransac;      ///< absolute orientation on the matches (the same for every method)
  MatchConfig match;        ///< descriptor matching
  features::OrbConfig orb;  ///< the ORB baseline
  FpfhConfig fpfh;          ///< the FPFH baseline
};

}  // namespace fdslam::place
