#pragma once
// Learned descriptors of coloured point clouds (FD-SLAM's design on DH3D, Du et al. ECCV 2020): a local
// branch giving every point a 128-d descriptor and a saliency score, the top M = 512 points after
// non-maximum suppression as keypoints, and a global branch (flex-convolution over the keypoints' k-NN,
// Groh et al. ACCV 2018, then NetVLAD, Arandjelovic et al. CVPR 2016) giving one 256-d descriptor per
// cloud. libtorch (CPU) runs it; this header does not include it.
//
// Thread-safety: describe() is const and may run concurrently; libtorch parallelises each call over its
// own thread pool (set_inference_threads).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdslam/place/point_cloud.hpp"

namespace fdslam::place {

/// The network's shape. It is stored in the model file, and a file is loaded only into this shape.
struct NetConfig {
  int k_local = 16;           ///< neighbours (the point itself included) of the local branch's layers
  int local_dim = 128;        ///< local descriptor length
  int keypoints = 512;        ///< M: keypoints kept after non-maximum suppression
  float nms_radius = 0.1f;    ///< m; keypoints are at least this far apart
  int k_global = 16;          ///< neighbours among the keypoints for the global branch's flex-convolution
  int global_hidden = 256;    ///< channels of the global flex-convolution
  int vlad_dim = 64;          ///< features per point entering NetVLAD
  int clusters = 64;          ///< NetVLAD clusters (DH3D: 64)
  int global_dim = 256;       ///< global descriptor length
  float offset_scale = 0.1f;  ///< m; neighbour offsets are divided by this before the layers see them
  /// Local branch: edge + flex convolutions over the k_local neighbours (true), or the seed's 1x1 layers on
  /// each point's (x, y, z, r, g, b) alone (false; docs/records/place/README.md measures both).
  bool neighbourhood_local = true;
  /// Global branch over the M keypoints (true), or over every point of the cloud as DH3D does (false).
  bool global_on_keypoints = true;

  /// Throws InputError naming `what` and the field for shapes that cannot be built.
  void validate(const std::string& what) const;
  bool operator==(const NetConfig&) const = default;
};

/// What the network says of one cloud, in the cloud's frame.
struct CloudDescriptors {
  std::vector<Vec3f> keypoints;  ///< at most NetConfig::keypoints, by descending saliency
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> local;  ///< a unit row per keypoint
  std::vector<float> saliency;  ///< per keypoint, in (0, 1): higher is more distinctive
  Eigen::VectorXf global;       ///< unit length, NetConfig::global_dim entries
  /// Every point's descriptor (a unit row per cloud point, in the cloud's order); filled only when
  /// describe() is asked for it, else empty.
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> every_local;
};

class DescriptorModel {
 public:
  /// The current model-file format; files of another version are refused.
  static constexpr std::int64_t kFormatVersion = 2;  ///< 2: the global branch's projection has BN

  /// A network with random weights (Kaiming-uniform, libtorch's default) drawn from `seed`.
  explicit DescriptorModel(const NetConfig& config = {}, std::uint64_t seed = 1);
  ~DescriptorModel();
  DescriptorModel(DescriptorModel&&) noexcept;
  DescriptorModel& operator=(DescriptorModel&&) noexcept;

  /// Loads a model file written by save(). Throws InputError naming the file for a missing, unreadable or
  /// truncated file, another format version, or a tensor that is missing or has the wrong shape.
  static DescriptorModel load(const std::string& path);
  /// Writes the format version, the NetConfig and every weight. Throws InputError when it cannot write.
  void save(const std::string& path) const;

  /// Describes a cloud (points in any frame; the network sees them relative to their centroid). Throws
  /// InputError for a cloud with fewer points than k_local. `every_point` also returns every point's local
  /// descriptor (CloudDescriptors::every_local).
  CloudDescriptors describe(const ColouredCloud& cloud, bool every_point = false) const;

  const NetConfig& config() const;
  /// Number of weights (parameters, not batch-norm statistics).
  std::size_t parameter_count() const;

  struct Impl;  ///< the libtorch modules (place/internal/descriptor_net.hpp)
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  explicit DescriptorModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Sets libtorch's intra-op thread count (it starts with 1 here and runs 7-9x slower). The app calls it with
/// the worker count.
void set_inference_threads(int threads);

}  // namespace fdslam::place
