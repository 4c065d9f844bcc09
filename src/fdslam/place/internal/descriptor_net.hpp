#pragma once
// The libtorch modules of the descriptor network (place/descriptor_model.hpp says what it computes). Shared
// by inference and training; only place's .cpp files include this header.
#include <torch/torch.h>
#include <nanoflann.hpp>

#include "fdslam/place/descriptor_model.hpp"

namespace fdslam::place::internal {

/// Flex-convolution (Groh et al. 2018, their Eq. 2): y_i = b + sum_c sum_{j in N(i)} (w_c + theta_c .
/// (p_j - p_i)) f_j,c: a weight affine in the 3-D neighbour offset. Departure: the neighbour sum is a mean
/// (divided by k), so a layer's scale does not depend on k.
struct FlexConvImpl : torch::nn::Module {
  FlexConvImpl(int in, int out);
  /// features (P, in), offsets (P, k, 3) = p_j - p_i (scaled), neighbours (P, k) -> (P, out).
  torch::Tensor forward(const torch::Tensor& features, const torch::Tensor& offsets,
                        const torch::Tensor& neighbours);
  torch::Tensor w, theta, bias;  ///< (in, out), (3 * in, out), (out)
};
TORCH_MODULE(FlexConv);

/// NetVLAD (Arandjelovic et al. 2016, Eq. 4) on L2-normalised features x: soft assignment
/// a_k(x) = softmax(W x + b)_k, residuals
/// V_k = sum_i a_k(x_i) (x_i - c_k), intra-normalised per cluster, then L2-normalised as a whole.
struct NetVladImpl : torch::nn::Module {
  NetVladImpl(int dim, int clusters);
  /// features (P, dim) -> (clusters * dim).
  torch::Tensor forward(const torch::Tensor& features);
  torch::nn::Linear assign{nullptr};
  torch::Tensor centres;  ///< (clusters, dim)
};
TORCH_MODULE(NetVlad);

/// Per-point descriptors and saliency. Layer 1 (an edge convolution, as DH3D's first layer over relative
/// positions): for each neighbour j of i, [(p_j - p_i) / s, c_j - c_i, c_i] through a shared 2-layer MLP,
/// max over j. Layer 2: a flex-convolution over the same neighbours. Then a 1x1 layer to the descriptor
/// (L2-normalised) and a 2-layer saliency head (sigmoid). Without NetConfig::neighbourhood_local, the
/// seed's variant: three 1x1 layers (6 -> 32 -> 64 -> 128, batch norm, ReLU) on (x, y, z, r, g, b) of each
/// point alone, then the same heads.
struct LocalBranchImpl : torch::nn::Module {
  explicit LocalBranchImpl(const NetConfig& c);
  struct Output {
    torch::Tensor features;     ///< (P, local_dim), before normalisation
    torch::Tensor descriptors;  ///< (P, local_dim), unit rows
    torch::Tensor saliency;     ///< (P)
  };
  /// points (P, 3) centred, colours (P, 3) in [0, 1], neighbours (P, k_local) with the point first.
  Output forward(const torch::Tensor& points, const torch::Tensor& colours, const torch::Tensor& neighbours);
  NetConfig config;
  torch::nn::Linear edge1{nullptr}, edge2{nullptr}, head{nullptr}, sal1{nullptr}, sal2{nullptr};
  torch::nn::BatchNorm1d edge1_bn{nullptr}, edge2_bn{nullptr}, flex_bn{nullptr};
  FlexConv flex{nullptr};
  torch::nn::Linear pointwise3{nullptr};  ///< the 1x1 variant's third layer, in place of `flex`

 private:
  torch::Tensor neighbourhood_features(const torch::Tensor& points, const torch::Tensor& colours,
                                       const torch::Tensor& neighbours);
  torch::Tensor pointwise_features(const torch::Tensor& points, const torch::Tensor& colours);
};
TORCH_MODULE(LocalBranch);

/// Global descriptors from the keypoints: a flex-convolution over their k-NN, a 1x1 layer to vlad_dim,
/// NetVLAD per cloud, a linear map to global_dim with batch normalisation (DH3D's FC + BN), context gating
/// (Miech et al. 2017: y * sigmoid(W y + b)) and L2 normalisation. Several clouds go through at once, their
/// keypoints stacked: batch normalisation then sees all of them, as at inference its running statistics do.
struct GlobalBranchImpl : torch::nn::Module {
  explicit GlobalBranchImpl(const NetConfig& c);
  /// features (sum M, local_dim), offsets (sum M, k, 3), neighbours (sum M, k_global) into the stacked
  /// keypoints, `sizes` the keypoints of each cloud in order -> (clouds, global_dim).
  torch::Tensor forward(const torch::Tensor& features, const torch::Tensor& offsets,
                        const torch::Tensor& neighbours, const std::vector<std::int64_t>& sizes);
  NetConfig config;
  FlexConv flex{nullptr};
  torch::nn::BatchNorm1d flex_bn{nullptr}, project_bn{nullptr};
  torch::nn::Linear reduce{nullptr}, project{nullptr}, gate{nullptr};
  NetVlad vlad{nullptr};
};
TORCH_MODULE(GlobalBranch);

/// Both branches, registered as "local" and "global" (the names in the model file).
struct DescriptorNetImpl : torch::nn::Module {
  explicit DescriptorNetImpl(const NetConfig& c);
  NetConfig config;
  LocalBranch local{nullptr};
  GlobalBranch global{nullptr};
};
TORCH_MODULE(DescriptorNet);

/// A k-d tree over points it does not own (they must outlive it).
class PointTree {
 public:
  explicit PointTree(const std::vector<Vec3f>& points)
      : adaptor_{&points}, tree_(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {
    tree_.buildIndex();
  }
  /// The k nearest points of p: indices and squared distances, nearest first (k <= size()).
  void knn(const Vec3f& p, std::size_t k, std::uint32_t* index, float* d2) const {
    tree_.knnSearch(p.data(), k, index, d2);
  }

 private:
  struct Adaptor {
    const std::vector<Vec3f>* points;
    std::size_t kdtree_get_point_count() const { return points->size(); }
    float kdtree_get_pt(std::size_t i, std::size_t d) const { return (*points)[i][int(d)]; }
    template <class B>
    bool kdtree_get_bbox(B&) const {
      return false;
    }
  };
  Adaptor adaptor_;
  nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>, Adaptor, 3, std::uint32_t>
      tree_;
};

/// k nearest neighbours (the point itself first) of every point, as an int64 (P, k) tensor.
torch::Tensor knn(const std::vector<Vec3f>& points, int k);
/// Offsets p_j - p_i / scale for neighbours (P, k) of points (P, 3): (P, k, 3).
torch::Tensor neighbour_offsets(const torch::Tensor& points, const torch::Tensor& neighbours, float scale);
/// Greedy non-maximum suppression: indices of points by descending score, each at least `radius` from all
/// kept before it, at most `max_keep`.
std::vector<std::int64_t> non_maximum_suppression(const std::vector<Vec3f>& points,
                                                  const std::vector<float>& score, float radius,
                                                  int max_keep);

/// A cloud as the network sees it: centred on its centroid, as tensors.
struct NetInput {
  std::vector<Vec3f> centred;
  torch::Tensor points;      ///< (P, 3) centred
  torch::Tensor colours;     ///< (P, 3)
  torch::Tensor neighbours;  ///< (P, k_local), the point first
};
/// The cloud centred, with its k_local nearest neighbours.
NetInput net_input(const ColouredCloud& cloud, int k_local);
/// The cloud centred, with neighbours the caller already has (e.g. those of the cloud before a rigid motion).
NetInput centred_input(const ColouredCloud& cloud, torch::Tensor neighbours);
/// Tensor (P, 3) of the points.
torch::Tensor to_tensor(const std::vector<Vec3f>& v);

/// The keypoints: NMS on the saliency.
struct KeypointSelection {
  std::vector<std::int64_t> kept;  ///< indices into the cloud, by descending saliency
  std::vector<float> saliency;     ///< of each kept point
  torch::Tensor index;             ///< `kept` as an int64 tensor
};
/// `saliency` (P) is the local branch's output for `in`.
KeypointSelection select_keypoints(const NetInput& in, const torch::Tensor& saliency, const NetConfig& c);

/// What the global branch sees of one cloud: the keypoints' (or, without NetConfig::global_on_keypoints,
/// every point's) local features, their k_global nearest among themselves and the scaled offsets.
struct GlobalInput {
  torch::Tensor features;    ///< (Q, local_dim)
  torch::Tensor neighbours;  ///< (Q, k) into these Q points
  torch::Tensor offsets;     ///< (Q, k, 3) scaled
};
GlobalInput global_input(const NetInput& in, const torch::Tensor& local_features, const KeypointSelection& kp,
                         const NetConfig& c);

/// The model file: a format version, the NetConfig as a float64 tensor, and every parameter and buffer
/// under its module path with '/' for '.' (archive keys cannot hold '.').
inline constexpr const char* kVersionKey = "fdslam_format_version";
inline constexpr const char* kConfigKey = "fdslam_net_config";
torch::Tensor config_tensor(const NetConfig& c);
std::string archive_key(std::string module_path);

}  // namespace fdslam::place::internal

struct fdslam::place::DescriptorModel::Impl {
  explicit Impl(const NetConfig& c) : net(c) {}
  internal::DescriptorNet net;
};
