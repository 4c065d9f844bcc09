#pragma once
#include <string>

namespace fdslam::map {

/// Parameters of a TSDF volume. Units: metres.
struct TsdfConfig {
  /// Voxel edge (m). 1 cm: a 640x480 Kinect pixel covers 2-7 mm at 1-4 m and its depth noise is
  /// sigma = 1.2 mm + 1.9 mm * (z - 0.4 m)^2 (Nguyen et al. 2012), ~6 mm at 2 m, so finer voxels add cost
  /// (8x per halving) without detail the sensor resolves, while 2 cm visibly rounds edges and thin objects.
  /// At 1 cm a block is 8 cm and a RedKitchen view touches ~2-3k blocks (1-1.5 M voxels) per frame.
  double voxel_size = 0.01;
  /// Truncation distance mu (m). 3 voxels = 3 cm: 5 sigma of the depth noise at 2 m and 2.5 sigma at 2.9 m,
  /// so a noisy measurement still lands in the band and averages out, yet thin (>= 3 cm) objects keep both
  /// sides. A narrower band also blurs less of the surface into the model the tracker aligns to
  /// (measurements: docs/records/defaults.md). Integration and allocation cost grow with it
  /// (the band is 2 mu thick); ray-casting steps ~mu in free space. Must be >= 2 voxels so a zero crossing
  /// always has observed voxels on both sides.
  double truncation = 0.03;
  /// Cap on the accumulated weight W (Newcombe et al. 2011, Sec. 3.3). 64 observations: the average
  /// still follows a changed scene within ~2 s at 30 fps; must be in (0, 255].
  double max_weight = 64.0;
  /// Weight of one observation by its depth d (m): min(1, depth_weight_near / d)^depth_weight_power, so
  /// that a far measurement, whose noise grows ~d^2 (Nguyen et al. 2012), counts less where near ones exist.
  /// Power 0 (default): every observation weighs 1 (KinectFusion). An integer in [0, 4].
  int depth_weight_power = 0;
  double depth_weight_near = 1.0;
  /// Depth measurements outside [min_depth, max_depth] (m) are ignored. The Kinect's range starts at
  /// ~0.5 m (7-Scenes' is clipped at 0.8 m); beyond 4 m its noise exceeds the truncation band.
  double min_depth = 0.2;
  double max_depth = 4.0;
  /// Ray-casting looks for surfaces at z-depths in [min_depth, raycast_max_depth] (m).
  double raycast_max_depth = 6.0;
  /// Ray-casting step in free space, as a fraction of the distance the TSDF promises (tsdf * mu):
  /// < 1 because the projective TSDF over-estimates the distance along oblique rays.
  double raycast_step_factor = 0.8;
  /// Integrate and ray-cast with the AVX2 kernels where the CPU has them (checked at run time; the build
  /// stays portable). They compute the same voxels and images as the scalar kernels, bit for bit; false
  /// forces the scalar kernels.
  bool simd = true;
  /// Initial capacity of the block table (grows by doubling).
  int initial_blocks = 4096;

  /// Throws InputError naming `what` and the field when a value is out of range.
  void validate(const std::string& what) const;
};

}  // namespace fdslam::map
