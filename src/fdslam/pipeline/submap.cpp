#include "fdslam/pipeline/submap.hpp"

namespace fdslam::pipeline {

map::TsdfVolume fuse_and_release(std::vector<Submap>& submaps, const map::TsdfConfig& tsdf,
                                 bool include_unanchored) {
  map::TsdfVolume global(tsdf);
  for (Submap& s : submaps) {
    if (s.volume && (s.anchored || include_unanchored))
      map::fuse_into(global, *s.volume->pin(), s.T_world_submap);
    s.volume.reset();
  }
  return global;
}

}  // namespace fdslam::pipeline
