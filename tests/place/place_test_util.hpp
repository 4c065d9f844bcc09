#pragma once
// The map tests' sphere-and-plane scene fused into a TSDF volume, for the place tests.
#include <initializer_list>

#include "fdslam/map/tsdf_volume.hpp"
#include "map/map_test_util.hpp"

namespace fdslam::place::testing {

/// The scene fused (default TSDF: 1 cm voxels, 3 cm truncation) from 160x120 views at `eyes`, each looking at
/// the sphere's centre. With `patterned`, every image's colour is a ramp (u, v, u v mod 255) instead of the
/// scene's one colour, so that colour inputs vary over the cloud.
inline map::TsdfVolume fused_scene(const map::testing::AnalyticScene& scene, std::initializer_list<Vec3> eyes,
                                   bool patterned = false) {
  map::TsdfVolume volume;
  const PinholeCamera camera = map::testing::small_camera(160, 120);
  for (const Vec3& eye : eyes) {
    const Pose T = map::testing::look_at(eye, scene.centre);
    auto f = map::testing::render(scene, camera, T);
    if (patterned)
      for (int v = 0; v < f.colour.rows; ++v)
        for (int u = 0; u < f.colour.cols; ++u) f.colour.at<cv::Vec3b>(v, u) = cv::Vec3b(u, v, (u * v) % 255);
    volume.integrate(f.depth, f.colour, camera, T);
  }
  return volume;
}

}  // namespace fdslam::place::testing
