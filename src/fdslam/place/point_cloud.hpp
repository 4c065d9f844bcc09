#pragma once
// Coloured point clouds of a TSDF volume's zero level set: what the place-recognition descriptors see of a
// sub-map, or of a few frames fused into a small volume (the relocalisation benchmark's frames).
#include <cstddef>
#include <string>
#include <vector>

#include "fdslam/core/types.hpp"
#include "fdslam/map/tsdf_volume.hpp"

namespace fdslam::place {

/// Points in the frame of the volume they came from (metres), with colour and unit normal per point.
struct ColouredCloud {
  std::vector<Vec3f> points;
  std::vector<Vec3f> colours;  ///< RGB in [0, 1]
  std::vector<Vec3f> normals;  ///< unit, pointing out of the surface (toward free space)

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
};

struct CloudConfig {
  std::size_t max_points = 4096;  ///< budget N: the leaf grows until at most this many leaves are occupied
  std::size_t min_points = 256;   ///< fewer points: the cloud is too small to describe (status TooSmall)
  double min_leaf = 0.03;         ///< smallest leaf (m): small clouds keep this density, not a finer one

  /// Throws InputError naming `what` and the field for values that cannot work.
  void validate(const std::string& what) const;
};

enum class CloudStatus { Ok, TooSmall };

/// A downsampled cloud and how it was made.
struct CloudExtraction {
  ColouredCloud cloud;
  CloudStatus status = CloudStatus::Ok;
  std::size_t surface_points = 0;  ///< zero crossings before downsampling
  double leaf = 0.0;               ///< leaf edge used (m)
};

/// The zero crossings of `volume` (TsdfVolume::extract_point_cloud) averaged per cubic leaf (position,
/// colour and normal), with the smallest leaf >= config.min_leaf that leaves at most config.max_points
/// occupied leaves. Points are ordered by leaf coordinate, so the result depends only on the volume's
/// contents. A cloud with fewer than config.min_points points is returned as it is with status TooSmall
/// (never padded). Thread-safe for a const volume.
CloudExtraction extract_cloud(const map::TsdfVolume& volume, const CloudConfig& config = {});

/// The same downsampling for points the caller already has (e.g. a saved cloud); `colours` and `normals`
/// must have one entry per point.
CloudExtraction downsample(const ColouredCloud& dense, const CloudConfig& config = {});

/// The cloud moved by T_b_a (points and normals): a cloud in frame a becomes one in frame b.
ColouredCloud transformed(const ColouredCloud& cloud, const Pose& T_b_a);

}  // namespace fdslam::place
