// The descriptor network's libtorch modules and DescriptorModel (describe, save, load).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <unordered_map>

#include <nanoflann.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/place/internal/descriptor_net.hpp"
#include "fdslam/place/place_fields.hpp"

namespace fdslam::place {

namespace internal {

namespace {

torch::Tensor uniform(std::initializer_list<std::int64_t> shape, double bound) {
  return torch::empty(shape).uniform_(-bound, bound);
}

}  // namespace

FlexConvImpl::FlexConvImpl(int in, int out) {
  const double bound =
      1.0 / std::sqrt(double(in));  // libtorch's Linear default (Kaiming-uniform, a = sqrt 5)
  w = register_parameter("w", uniform({in, out}, bound));
  theta = register_parameter("theta", uniform({3 * in, out}, bound));
  bias = register_parameter("bias", uniform({out}, bound));
}

torch::Tensor FlexConvImpl::forward(const torch::Tensor& features, const torch::Tensor& offsets,
                                    const torch::Tensor& neighbours) {
  const std::int64_t P = features.size(0), k = neighbours.size(1), C = features.size(1);
  const torch::Tensor f = features.index_select(0, neighbours.reshape(-1)).view({P, k, C});
  const torch::Tensor f0 = f.mean(1);  // sum_j f_j / k
  const torch::Tensor f1 =
      torch::einsum("pkd,pkc->pdc", {offsets, f}) / double(k);  // sum_j (p_j - p_i) f_j / k
  return torch::addmm(bias, f0, w) + f1.reshape({P, 3 * C}).mm(theta);
}

NetVladImpl::NetVladImpl(int dim, int clusters) {
  assign = register_module("assign", torch::nn::Linear(dim, clusters));
  centres = register_parameter("centres", uniform({clusters, dim}, 1.0 / std::sqrt(double(dim))));
}

torch::Tensor NetVladImpl::forward(const torch::Tensor& features) {
  // Unit inputs, as DH3D's NetVLAD: otherwise features much smaller than the centres give residuals
  // x_i - c_k ~ -c_k, the same normalised vector for every cloud (measured: a collapse that the quadruplet
  // loss cannot leave, its gradient being zero when all descriptors are equal).
  const torch::Tensor x =
      torch::nn::functional::normalize(features, torch::nn::functional::NormalizeFuncOptions().dim(1));
  const torch::Tensor a = torch::softmax(assign(x), 1);             // (P, K)
  torch::Tensor v = a.t().mm(x) - a.sum(0).unsqueeze(1) * centres;  // (K, D): sum_i a_ik (x_i - c_k)
  v = torch::nn::functional::normalize(v, torch::nn::functional::NormalizeFuncOptions().dim(1));
  return torch::nn::functional::normalize(v.reshape({-1}),
                                          torch::nn::functional::NormalizeFuncOptions().dim(0));
}

LocalBranchImpl::LocalBranchImpl(const NetConfig& c) : config(c) {
  edge1 = register_module("edge1", torch::nn::Linear(c.neighbourhood_local ? 9 : 6, 32));
  edge1_bn = register_module("edge1_bn", torch::nn::BatchNorm1d(32));
  edge2 = register_module("edge2", torch::nn::Linear(32, 64));
  edge2_bn = register_module("edge2_bn", torch::nn::BatchNorm1d(64));
  if (c.neighbourhood_local)
    flex = register_module("flex", FlexConv(64, 128));
  else
    pointwise3 = register_module("pointwise3", torch::nn::Linear(64, 128));
  flex_bn = register_module("flex_bn", torch::nn::BatchNorm1d(128));
  head = register_module("head", torch::nn::Linear(128, c.local_dim));
  sal1 = register_module("sal1", torch::nn::Linear(128, 64));
  sal2 = register_module("sal2", torch::nn::Linear(64, 1));
}

torch::Tensor LocalBranchImpl::neighbourhood_features(const torch::Tensor& points,
                                                      const torch::Tensor& colours,
                                                      const torch::Tensor& neighbours) {
  const std::int64_t P = points.size(0), k = neighbours.size(1);
  const torch::Tensor offsets = neighbour_offsets(points, neighbours, config.offset_scale);
  const torch::Tensor cj = colours.index_select(0, neighbours.reshape(-1)).view({P, k, 3});
  const torch::Tensor ci = colours.unsqueeze(1).expand({P, k, 3});
  torch::Tensor h = torch::cat({offsets, cj - ci, ci - 0.5}, 2).view({P * k, 9});
  h = torch::relu(edge1_bn(edge1(h)));
  h = torch::relu(edge2_bn(edge2(h)));
  h = std::get<0>(h.view({P, k, 64}).max(1));  // max over the neighbours
  return torch::relu(flex_bn(flex(h, offsets, neighbours)));
}

torch::Tensor LocalBranchImpl::pointwise_features(const torch::Tensor& points, const torch::Tensor& colours) {
  torch::Tensor h = torch::cat({points, colours - 0.5}, 1);  // (P, 6): centred metres, centred colour
  h = torch::relu(edge1_bn(edge1(h)));
  h = torch::relu(edge2_bn(edge2(h)));
  return torch::relu(flex_bn(pointwise3(h)));
}

LocalBranchImpl::Output LocalBranchImpl::forward(const torch::Tensor& points, const torch::Tensor& colours,
                                                 const torch::Tensor& neighbours) {
  const torch::Tensor g = config.neighbourhood_local ? neighbourhood_features(points, colours, neighbours)
                                                     : pointwise_features(points, colours);
  Output out;
  out.features = head(g);
  out.descriptors =
      torch::nn::functional::normalize(out.features, torch::nn::functional::NormalizeFuncOptions().dim(1));
  out.saliency = torch::sigmoid(sal2(torch::relu(sal1(g)))).squeeze(1);
  return out;
}

GlobalBranchImpl::GlobalBranchImpl(const NetConfig& c) : config(c) {
  flex = register_module("flex", FlexConv(c.local_dim, c.global_hidden));
  flex_bn = register_module("flex_bn", torch::nn::BatchNorm1d(c.global_hidden));
  reduce = register_module("reduce", torch::nn::Linear(c.global_hidden, c.vlad_dim));
  vlad = register_module("vlad", NetVlad(c.vlad_dim, c.clusters));
  project = register_module(
      "project",
      torch::nn::Linear(torch::nn::LinearOptions(c.vlad_dim * c.clusters, c.global_dim).bias(false)));
  project_bn = register_module("project_bn", torch::nn::BatchNorm1d(c.global_dim));
  gate = register_module("gate", torch::nn::Linear(c.global_dim, c.global_dim));
}

torch::Tensor GlobalBranchImpl::forward(const torch::Tensor& features, const torch::Tensor& offsets,
                                        const torch::Tensor& neighbours,
                                        const std::vector<std::int64_t>& sizes) {
  const torch::Tensor r = reduce(torch::relu(flex_bn(flex(features, offsets, neighbours))));
  std::vector<torch::Tensor> v;
  std::int64_t at = 0;
  for (const std::int64_t n : sizes) {
    v.push_back(vlad(r.narrow(0, at, n)));
    at += n;
  }
  torch::Tensor y = project_bn(project(torch::stack(v)));  // (clouds, global_dim)
  y = y * torch::sigmoid(gate(y));                         // context gating
  return torch::nn::functional::normalize(y, torch::nn::functional::NormalizeFuncOptions().dim(1));
}

DescriptorNetImpl::DescriptorNetImpl(const NetConfig& c) : config(c) {
  local = register_module("local", LocalBranch(c));
  global = register_module("global", GlobalBranch(c));
}

torch::Tensor knn(const std::vector<Vec3f>& points, int k) {
  const PointTree tree(points);
  const std::int64_t P = std::int64_t(points.size());
  torch::Tensor out = torch::empty({P, k}, torch::kInt64);
  auto acc = out.accessor<std::int64_t, 2>();
  std::vector<std::uint32_t> idx(static_cast<std::size_t>(k));
  std::vector<float> d2(static_cast<std::size_t>(k));
  for (std::int64_t i = 0; i < P; ++i) {
    tree.knn(points[std::size_t(i)], std::size_t(k), idx.data(), d2.data());
    // Ties at distance 0 (the point itself, duplicates) may come in any order: put i first.
    const auto self = std::find(idx.begin(), idx.end(), std::uint32_t(i));
    if (self != idx.end()) std::iter_swap(idx.begin(), self);
    for (int j = 0; j < k; ++j) acc[i][j] = idx[std::size_t(j)];
  }
  return out;
}

torch::Tensor neighbour_offsets(const torch::Tensor& points, const torch::Tensor& neighbours, float scale) {
  const std::int64_t P = points.size(0), k = neighbours.size(1);
  const torch::Tensor pj = points.index_select(0, neighbours.reshape(-1)).view({P, k, 3});
  return (pj - points.unsqueeze(1)) / double(scale);
}

std::vector<std::int64_t> non_maximum_suppression(const std::vector<Vec3f>& points,
                                                  const std::vector<float>& score, float radius,
                                                  int max_keep) {
  std::vector<std::int64_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return score[a] > score[b]; });
  // Kept points hashed by cell of edge `radius`: a conflict is within the 27 cells around a point.
  const auto cell = [&](const Vec3f& p) { return (p / radius).array().floor().cast<int>().matrix().eval(); };
  const auto key = [](const Eigen::Vector3i& c) {
    return (std::int64_t(c.x()) * 73856093) ^ (std::int64_t(c.y()) * 19349663) ^
           (std::int64_t(c.z()) * 83492791);
  };
  std::unordered_multimap<std::int64_t, std::int64_t> kept_cells;
  std::vector<std::int64_t> kept;
  const float r2 = radius * radius;
  for (const std::int64_t i : order) {
    if (int(kept.size()) >= max_keep) break;
    const Vec3f& p = points[std::size_t(i)];
    const Eigen::Vector3i c = cell(p);
    bool free = true;
    for (int n = 0; n < 27 && free; ++n) {
      const auto range =
          kept_cells.equal_range(key(c + Eigen::Vector3i(n % 3 - 1, n / 3 % 3 - 1, n / 9 - 1)));
      for (auto it = range.first; it != range.second && free; ++it)
        free = (points[std::size_t(it->second)] - p).squaredNorm() >= r2;
    }
    if (!free) continue;
    kept.push_back(i);
    kept_cells.emplace(key(c), i);
  }
  return kept;
}

torch::Tensor to_tensor(const std::vector<Vec3f>& v) {
  torch::Tensor t = torch::empty({std::int64_t(v.size()), 3});
  if (!v.empty()) std::copy_n(v.front().data(), 3 * v.size(), t.data_ptr<float>());
  return t;
}

NetInput centred_input(const ColouredCloud& cloud, torch::Tensor neighbours) {
  Vec3f centroid = Vec3f::Zero();
  for (const Vec3f& p : cloud.points) centroid += p;
  centroid /= float(cloud.size());
  NetInput in;
  in.centred.resize(cloud.points.size());
  for (std::size_t i = 0; i < in.centred.size(); ++i) in.centred[i] = cloud.points[i] - centroid;
  in.points = to_tensor(in.centred);
  in.colours = to_tensor(cloud.colours);
  in.neighbours = std::move(neighbours);
  return in;
}

NetInput net_input(const ColouredCloud& cloud, int k_local) {
  NetInput in = centred_input(cloud, {});
  in.neighbours = knn(in.centred, k_local);
  return in;
}

KeypointSelection select_keypoints(const NetInput& in, const torch::Tensor& saliency, const NetConfig& c) {
  const torch::Tensor sal = saliency.contiguous();
  const std::vector<float> score(sal.data_ptr<float>(), sal.data_ptr<float>() + sal.numel());
  KeypointSelection s;
  s.kept = non_maximum_suppression(in.centred, score, c.nms_radius, c.keypoints);
  s.index = torch::tensor(s.kept, torch::kInt64);
  for (const std::int64_t i : s.kept) s.saliency.push_back(score[std::size_t(i)]);
  return s;
}

GlobalInput global_input(const NetInput& in, const torch::Tensor& local_features, const KeypointSelection& kp,
                         const NetConfig& c) {
  GlobalInput g;
  if (!c.global_on_keypoints) {
    g.features = local_features;
    g.neighbours = c.k_global == in.neighbours.size(1)
                       ? in.neighbours
                       : knn(in.centred, std::min<int>(c.k_global, int(in.centred.size())));
    g.offsets = neighbour_offsets(in.points, g.neighbours, c.offset_scale);
    return g;
  }
  std::vector<Vec3f> kp_points;
  for (const std::int64_t i : kp.kept) kp_points.push_back(in.centred[std::size_t(i)]);
  g.features = local_features.index_select(0, kp.index);
  g.neighbours = knn(kp_points, std::min<int>(c.k_global, int(kp_points.size())));
  g.offsets = neighbour_offsets(in.points.index_select(0, kp.index), g.neighbours, c.offset_scale);
  return g;
}

torch::Tensor config_tensor(const NetConfig& c) {
  return torch::tensor(
      {double(c.k_local), double(c.local_dim), double(c.keypoints), double(c.nms_radius), double(c.k_global),
       double(c.global_hidden), double(c.vlad_dim), double(c.clusters), double(c.global_dim),
       double(c.offset_scale), double(c.neighbourhood_local), double(c.global_on_keypoints)},
      torch::kFloat64);
}

std::string archive_key(std::string name) {
  std::replace(name.begin(), name.end(), '.', '/');
  return name;
}

}  // namespace internal

namespace {

NetConfig config_from(const torch::Tensor& t, const std::string& path) {
  // 10 entries: a file written before the two variant switches, which were then always on.
  if (t.dim() != 1 || (t.size(0) != 10 && t.size(0) != 12) || t.scalar_type() != torch::kFloat64)
    throw InputError(path + ": the network configuration in the model file is malformed");
  const auto v = t.accessor<double, 1>();
  NetConfig c;
  c.k_local = int(v[0]);
  c.local_dim = int(v[1]);
  c.keypoints = int(v[2]);
  c.nms_radius = float(v[3]);
  c.k_global = int(v[4]);
  c.global_hidden = int(v[5]);
  c.vlad_dim = int(v[6]);
  c.clusters = int(v[7]);
  c.global_dim = int(v[8]);
  c.offset_scale = float(v[9]);
  if (t.size(0) == 12) {
    c.neighbourhood_local = v[10] != 0.0;
    c.global_on_keypoints = v[11] != 0.0;
  }
  c.validate(path);
  return c;
}

std::string shape(const torch::Tensor& t) {
  std::string s = "(";
  for (std::int64_t i = 0; i < t.dim(); ++i) s += (i ? ", " : "") + std::to_string(t.size(i));
  return s + ")";
}

}  // namespace

void NetConfig::validate(const std::string& what) const {
  validate_fields(what, *this);
}

DescriptorModel::DescriptorModel(const NetConfig& config, std::uint64_t seed) {
  config.validate("descriptor network");
  torch::manual_seed(seed);
  impl_ = std::make_unique<Impl>(config);
  impl_->net->eval();
}

DescriptorModel::DescriptorModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DescriptorModel::~DescriptorModel() = default;
DescriptorModel::DescriptorModel(DescriptorModel&&) noexcept = default;
DescriptorModel& DescriptorModel::operator=(DescriptorModel&&) noexcept = default;

const NetConfig& DescriptorModel::config() const {
  return impl_->net->config;
}

std::size_t DescriptorModel::parameter_count() const {
  std::size_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += std::size_t(p.numel());
  return n;
}

void DescriptorModel::save(const std::string& path) const {
  torch::serialize::OutputArchive archive;
  archive.write(internal::kVersionKey, torch::tensor({kFormatVersion}, torch::kInt64));
  archive.write(internal::kConfigKey, internal::config_tensor(config()));
  for (const auto& p : impl_->net->named_parameters())
    archive.write(internal::archive_key(p.key()), p.value());
  for (const auto& b : impl_->net->named_buffers())
    archive.write(internal::archive_key(b.key()), b.value(), true);
  try {
    archive.save_to(path);
  } catch (const c10::Error& e) {
    throw InputError(path + ": cannot write the model file (" + e.what_without_backtrace() + ")");
  }
}

DescriptorModel DescriptorModel::load(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": model file not found");
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const c10::Error& e) {
    throw InputError(
        path + ": not a readable model file (truncated or another format): " + e.what_without_backtrace());
  }
  torch::Tensor version, config;
  if (!archive.try_read(internal::kVersionKey, version) || version.numel() != 1)
    throw InputError(path + ": not an fdslam descriptor model (no format version)");
  if (version.item<std::int64_t>() != kFormatVersion)
    throw InputError(path + ": model format version " + std::to_string(version.item<std::int64_t>()) +
                     ", this build reads version " + std::to_string(kFormatVersion));
  if (!archive.try_read(internal::kConfigKey, config))
    throw InputError(path + ": the model file has no network configuration");
  auto impl = std::make_unique<Impl>(config_from(config, path));
  torch::NoGradGuard no_grad;
  const auto read = [&](const std::string& name, torch::Tensor& target, bool buffer) {
    torch::Tensor t;
    if (!archive.try_read(internal::archive_key(name), t, buffer))
      throw InputError(path + ": the model file has no tensor '" + name + "'");
    if (t.sizes() != target.sizes())
      throw InputError(path + ": tensor '" + name + "' has shape " + shape(t) + ", the network expects " +
                       shape(target));
    target.copy_(t);
  };
  for (auto& p : impl->net->named_parameters()) read(p.key(), p.value(), false);
  for (auto& b : impl->net->named_buffers()) read(b.key(), b.value(), true);
  impl->net->eval();
  return DescriptorModel(std::move(impl));
}

CloudDescriptors DescriptorModel::describe(const ColouredCloud& cloud, bool every_point) const {
  const NetConfig& c = config();
  if (cloud.size() < std::size_t(c.k_local))
    throw InputError("describe: a cloud of " + std::to_string(cloud.size()) +
                     " points has fewer than k_local = " + std::to_string(c.k_local));
  torch::NoGradGuard no_grad;
  const internal::NetInput in = internal::net_input(cloud, c.k_local);
  const auto local = impl_->net->local(in.points, in.colours, in.neighbours);
  const internal::KeypointSelection kp = internal::select_keypoints(in, local.saliency, c);
  CloudDescriptors out;
  for (const std::int64_t i : kp.kept) out.keypoints.push_back(cloud.points[std::size_t(i)]);
  out.saliency = kp.saliency;
  const torch::Tensor desc = local.descriptors.index_select(0, kp.index).contiguous();
  out.local = Eigen::Map<const decltype(out.local)>(desc.data_ptr<float>(), desc.size(0), desc.size(1));
  if (every_point) {
    const torch::Tensor all = local.descriptors.contiguous();
    out.every_local = Eigen::Map<const decltype(out.local)>(all.data_ptr<float>(), all.size(0), all.size(1));
  }
  const internal::GlobalInput gi = internal::global_input(in, local.features, kp, c);
  const torch::Tensor g =
      impl_->net
          ->global(gi.features, gi.offsets, gi.neighbours, std::vector<std::int64_t>{gi.features.size(0)})
          .contiguous();
  out.global = Eigen::Map<const Eigen::VectorXf>(g.data_ptr<float>(), g.numel());
  return out;
}

void set_inference_threads(int threads) {
  at::set_num_threads(std::max(1, threads));
}

}  // namespace fdslam::place
