// Two-stage training of the descriptor network (training.hpp).
#include "fdslam/place/training.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <random>

#include <nlohmann/json.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/place/internal/descriptor_net.hpp"

namespace fdslam::place {

namespace {

namespace F = torch::nn::functional;
using Rng = std::mt19937_64;

// ---- data -------------------------------------------------------------------------------------------

Mat3 rotation_about(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// A drawn view of a training cloud as the network sees it: x' = R x + clip(N(0, sigma)) with
/// R = R_y(yaw) R_z R_y R_x (small tilts), and colour noise, as DH3D's augmentation.
internal::NetInput draw_view(const TrainingCloud& c, const torch::Tensor& neighbours, const AugmentConfig& a,
                             Rng& rng) {
  std::uniform_real_distribution<double> yaw(-a.yaw, a.yaw);
  std::normal_distribution<double> tilt(0.0, a.tilt_sigma), jitter(0.0, a.jitter_sigma),
      colour(0.0, a.colour_sigma);
  const auto clipped = [&](std::normal_distribution<double>& d, double clip) {
    return std::clamp(d(rng), -clip, clip);
  };
  const Mat3 R = rotation_about(Vec3::UnitY(), yaw(rng)) *
                 rotation_about(Vec3::UnitZ(), clipped(tilt, a.tilt_clip)) *
                 rotation_about(Vec3::UnitY(), clipped(tilt, a.tilt_clip)) *
                 rotation_about(Vec3::UnitX(), clipped(tilt, a.tilt_clip));
  const Eigen::Matrix3f Rf = R.cast<float>();
  ColouredCloud aug;
  aug.points.reserve(c.cloud.size());
  aug.colours.reserve(c.cloud.size());
  for (std::size_t i = 0; i < c.cloud.size(); ++i) {
    Vec3f n(float(clipped(jitter, a.jitter_clip)), float(clipped(jitter, a.jitter_clip)),
            float(clipped(jitter, a.jitter_clip)));
    aug.points.push_back(Rf * c.cloud.points[i] + n);
    Vec3f col = c.cloud.colours[i];
    for (int k = 0; k < 3; ++k) col[k] = std::clamp(col[k] + float(colour(rng)), 0.0f, 1.0f);
    aug.colours.push_back(col);
  }
  // The neighbours of the clean cloud: a rotation keeps them, and the jitter is a fraction of the spacing.
  return internal::centred_input(aug, neighbours);
}

// ---- stage 1: local ---------------------------------------------------------------------------------

/// The anchors of a pair: points of a with a true match in b (nearest neighbour of a's point within the
/// positive radius, in a's frame), and the geometric distance of every anchor to every anchor's match.
struct PairMatches {
  std::vector<std::int64_t> anchors, matches;
  Eigen::MatrixXf distance;  ///< (anchors, matches) m
};

PairMatches match_pair(const TrainingCloud& a, const TrainingCloud& b, const LocalStageConfig& c, Rng& rng) {
  const Eigen::Matrix4f T_a_b = (a.T_world_cloud.inverse() * b.T_world_cloud).matrix().cast<float>();
  std::vector<Vec3f> b_in_a(b.cloud.size());
  for (std::size_t i = 0; i < b_in_a.size(); ++i)
    b_in_a[i] = T_a_b.topLeftCorner<3, 3>() * b.cloud.points[i] + T_a_b.topRightCorner<3, 1>();
  const internal::PointTree tree(b_in_a);
  std::vector<std::size_t> order(a.cloud.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  PairMatches m;
  const float r2 = float(c.positive_radius * c.positive_radius);
  for (const std::size_t i : order) {
    if (int(m.anchors.size()) >= c.anchors) break;
    std::uint32_t j = 0;
    float d2 = 0.0f;
    tree.knn(a.cloud.points[i], 1, &j, &d2);
    if (d2 > r2) continue;
    m.anchors.push_back(std::int64_t(i));
    m.matches.push_back(std::int64_t(j));
  }
  const std::size_t n = m.anchors.size();
  m.distance.resize(Eigen::Index(n), Eigen::Index(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      m.distance(Eigen::Index(i), Eigen::Index(j)) =
          (a.cloud.points[std::size_t(m.anchors[i])] - b_in_a[std::size_t(m.matches[j])]).norm();
  return m;
}

torch::Tensor matrix_tensor(const Eigen::MatrixXf& m) {
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r = m;
  return torch::from_blob(const_cast<float*>(r.data()), {r.rows(), r.cols()}).clone();
}

struct LocalLoss {
  torch::Tensor total;
  double tuple = 0.0, saliency = 0.0, accuracy = 0.0;
};

/// Per pair, with D_ij = |f_i - g_j| over anchors i and their matches j (DH3D's form of PPFNet's N-tuple
/// loss): L = sum_pos D / #pos + w * sum_neg relu(margin - D) / #neg. The saliency learns matchability:
/// BCE(s_i, [the nearest descriptor of f_i among the g_j is a true match]).
LocalLoss local_loss(const std::vector<torch::Tensor>& fa, const std::vector<torch::Tensor>& fb,
                     const std::vector<torch::Tensor>& sa, const std::vector<PairMatches>& pairs,
                     const LocalStageConfig& c) {
  LocalLoss out;
  std::vector<torch::Tensor> tuple_terms, saliency_terms;
  double correct = 0.0, anchors = 0.0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const torch::Tensor G = matrix_tensor(pairs[p].distance);
    const torch::Tensor pos = (G < c.positive_radius).to(torch::kFloat32);
    const torch::Tensor neg = (G > c.negative_radius).to(torch::kFloat32);
    const torch::Tensor D =
        torch::sqrt((fa[p].unsqueeze(1) - fb[p].unsqueeze(0)).pow(2).sum(2) + 1e-10);  // (A, A)
    const torch::Tensor pos_term = (pos * D).sum() / pos.sum().clamp_min(1.0);
    const torch::Tensor neg_term = (neg * torch::relu(c.margin - D)).sum() / neg.sum().clamp_min(1.0);
    tuple_terms.push_back(pos_term + c.negative_weight * neg_term);
    const torch::Tensor nearest = std::get<1>(D.detach().min(1));
    const torch::Tensor hit = pos.gather(1, nearest.unsqueeze(1)).squeeze(1);
    saliency_terms.push_back(F::binary_cross_entropy(sa[p].clamp(1e-6, 1.0 - 1e-6), hit));
    correct += hit.sum().item<double>();
    anchors += double(hit.numel());
  }
  const torch::Tensor tuple = torch::stack(tuple_terms).mean();
  const torch::Tensor saliency = torch::stack(saliency_terms).mean();
  out.total = tuple + c.saliency_weight * saliency;
  out.tuple = tuple.item<double>();
  out.saliency = saliency.item<double>();
  out.accuracy = anchors > 0 ? correct / anchors : 0.0;
  return out;
}

// ---- stage 2: global --------------------------------------------------------------------------------

struct Tuple {
  std::size_t query = 0;
  std::vector<std::size_t> positives, negatives;
  std::size_t other = 0;
};

bool is_negative(const TrainingSet& d, const OverlapTable& m, std::size_t a, std::size_t b,
                 double max_overlap) {
  return a != b && (d.clouds[a].sequence != d.clouds[b].sequence || m(a, b) < max_overlap);
}

/// The query's positives and negatives drawn, and the other negative n* (PointNetVLAD): a negative of the
/// query and of every drawn negative. n* is drawn first and the negatives among its negatives, so small
/// data sets still make tuples. Empty positives mean the query cannot make one.
Tuple draw_tuple(const TrainingSet& d, const OverlapTable& m, std::size_t q, const GlobalStageConfig& c,
                 Rng& rng) {
  std::vector<std::size_t> pos, neg;
  for (std::size_t i = 0; i < d.clouds.size(); ++i) {
    if (i == q) continue;
    if (d.clouds[i].sequence == d.clouds[q].sequence && m(q, i) >= c.positive_overlap)
      pos.push_back(i);
    else if (is_negative(d, m, q, i, c.negative_overlap))
      neg.push_back(i);
  }
  if (int(pos.size()) < c.positives || int(neg.size()) < c.negatives + 1) return {};
  std::shuffle(pos.begin(), pos.end(), rng);
  std::shuffle(neg.begin(), neg.end(), rng);
  for (std::size_t tries = 0; tries < std::min<std::size_t>(neg.size(), 20); ++tries) {
    const std::size_t other = neg[tries];
    std::vector<std::size_t> same, rest;  // negatives of the query and of n*, by the query's sequence
    for (const std::size_t n : neg)
      if (is_negative(d, m, other, n, c.negative_overlap))
        (d.clouds[n].sequence == d.clouds[q].sequence ? same : rest).push_back(n);
    if (int(same.size() + rest.size()) < c.negatives) continue;
    Tuple t;
    t.query = q;
    t.other = other;
    t.positives.assign(pos.begin(), pos.begin() + c.positives);
    const std::size_t n_same = std::min<std::size_t>(same.size(), std::size_t(c.same_sequence_negatives));
    t.negatives.assign(same.begin(), same.begin() + std::ptrdiff_t(n_same));
    for (std::size_t i = 0; i < rest.size() && int(t.negatives.size()) < c.negatives; ++i)
      t.negatives.push_back(rest[i]);
    for (std::size_t i = n_same; i < same.size() && int(t.negatives.size()) < c.negatives; ++i)
      t.negatives.push_back(same[i]);
    return t;
  }
  return {};
}

// ---- checkpoints ------------------------------------------------------------------------------------

struct Position {
  int stage = 1;
  int epochs_done = 0;  ///< of that stage
};

std::string path_in(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

void save_checkpoint(const TrainFiles& files, const DescriptorModel& model, const torch::optim::Adam& optim,
                     const Position& at) {
  std::filesystem::create_directories(files.checkpoint_dir);
  model.save(path_in(files.checkpoint_dir, "model.pt.tmp"));
  torch::save(optim, path_in(files.checkpoint_dir, "optimiser.pt.tmp"));
  std::ofstream(path_in(files.checkpoint_dir, "position.json.tmp"))
      << nlohmann::json{{"stage", at.stage}, {"epochs_done", at.epochs_done}}.dump() << "\n";
  // Renames last, so a run killed while writing leaves the previous checkpoint whole.
  for (const char* f : {"model.pt", "optimiser.pt", "position.json"})
    std::filesystem::rename(path_in(files.checkpoint_dir, (std::string(f) + ".tmp").c_str()),
                            path_in(files.checkpoint_dir, f));
}

Position read_position(const std::string& dir) {
  const std::string file = path_in(dir, "position.json");
  std::ifstream in(file);
  if (!in) throw InputError(file + ": no checkpoint to resume from");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    return Position{j.at("stage").get<int>(), j.at("epochs_done").get<int>()};
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": malformed checkpoint position (" + e.what() + ")");
  }
}

torch::optim::Adam make_optimiser(std::vector<torch::Tensor> params, double lr, double weight_decay) {
  return torch::optim::Adam(std::move(params), torch::optim::AdamOptions(lr).weight_decay(weight_decay));
}

/// The per-epoch random stream: the same for a run and for a run resumed at that epoch.
Rng epoch_rng(std::uint64_t seed, int stage, int epoch) {
  std::seed_seq s{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(stage), std::uint32_t(epoch)};
  return Rng(s);
}

class CurveWriter {
 public:
  CurveWriter(const std::string& path, bool append) {
    if (path.empty()) return;
    const bool exists = append && std::filesystem::exists(path);
    out_.open(path, append ? std::ios::app : std::ios::trunc);
    if (!out_) throw InputError(path + ": cannot write the loss curve");
    if (!exists) out_ << "stage,epoch,step,loss,main_loss,second_loss,accuracy,seconds\n";
  }
  void write(const TrainStep& s) {
    if (!out_.is_open()) return;
    out_ << s.stage << ',' << s.epoch << ',' << s.step << ',' << s.loss << ',' << s.main_loss << ','
         << s.second_loss << ',' << s.accuracy << ',' << s.seconds << '\n';
    out_.flush();
  }

 private:
  std::ofstream out_;
};

}  // namespace

OverlapTable::OverlapTable(const std::vector<TrainingOverlap>& overlaps) {
  for (const TrainingOverlap& o : overlaps)
    larger_[{std::min(o.a, o.b), std::max(o.a, o.b)}] = std::max(o.a_in_b, o.b_in_a);
}

double OverlapTable::operator()(std::size_t a, std::size_t b) const {
  const auto it = larger_.find({std::min(a, b), std::max(a, b)});
  return it == larger_.end() ? 0.0 : it->second;
}

int epoch_steps(std::size_t items, int per_step, int steps_per_epoch) {
  const int full = int((items + std::size_t(per_step) - 1) / std::size_t(per_step));
  return steps_per_epoch > 0 ? std::min(full, steps_per_epoch) : full;
}

void TrainConfig::validate(const std::string& what) const {
  net.validate(what + ".net");
  const auto at_least = [&](double v, double min, const char* name) {
    if (!(v >= min)) throw InputError(what + ": " + name + " must be at least " + std::to_string(min));
  };
  at_least(local.epochs, 0, "local.epochs");
  at_least(local.pairs_per_batch, 1, "local.pairs_per_batch");
  at_least(local.steps_per_epoch, 0, "local.steps_per_epoch");
  at_least(global.steps_per_epoch, 0, "global.steps_per_epoch");
  at_least(local.anchors, 2, "local.anchors");
  at_least(local.positive_radius, 1e-6, "local.positive_radius");
  if (!(local.negative_radius > local.positive_radius))
    throw InputError(what + ": local.negative_radius must exceed local.positive_radius");
  if (!(local.min_overlap >= 0 && local.min_overlap <= local.max_overlap))
    throw InputError(what + ": local.min_overlap must be in [0, local.max_overlap]");
  at_least(local.learning_rate, 1e-12, "local.learning_rate");
  at_least(global.epochs, 0, "global.epochs");
  at_least(global.positives, 1, "global.positives");
  at_least(global.negatives, 1, "global.negatives");
  at_least(global.same_sequence_negatives, 0, "global.same_sequence_negatives");
  if (!(global.negative_overlap <= global.positive_overlap))
    throw InputError(what + ": global.negative_overlap must not exceed global.positive_overlap");
  at_least(global.learning_rate, 1e-12, "global.learning_rate");
  at_least(weight_decay, 0, "weight_decay");
}

TrainingPlan plan_training(const TrainingSet& data, const TrainConfig& config) {
  TrainingPlan plan;
  for (const TrainingOverlap& o : data.overlaps) {
    const double v = std::max(o.a_in_b, o.b_in_a);
    if (o.a != o.b && v >= config.local.min_overlap && v <= config.local.max_overlap)
      plan.pairs.emplace_back(o.a, o.b);
  }
  const OverlapTable m(data.overlaps);
  Rng rng(config.seed);
  for (std::size_t q = 0; q < data.clouds.size(); ++q)
    if (!draw_tuple(data, m, q, config.global, rng).positives.empty()) plan.queries.push_back(q);
  return plan;
}

namespace {

/// True when networks of configurations a and b have the same tensors: they may differ in what they
/// select (keypoints, radii, neighbour counts, which points the global branch sees), not in layer widths.
bool same_layers(const NetConfig& a, const NetConfig& b) {
  return a.local_dim == b.local_dim && a.global_hidden == b.global_hidden && a.vlad_dim == b.vlad_dim &&
         a.clusters == b.clusters && a.global_dim == b.global_dim &&
         a.neighbourhood_local == b.neighbourhood_local;
}

/// Every parameter and buffer of module `from` into the same-named ones of `to` (same shapes).
void copy_weights(const torch::nn::Module& from, torch::nn::Module& to) {
  torch::NoGradGuard no_grad;
  const auto params = from.named_parameters();
  for (auto& p : to.named_parameters()) p.value().copy_(params[p.key()]);
  const auto buffers = from.named_buffers();
  for (auto& b : to.named_buffers()) b.value().copy_(buffers[b.key()]);
}

/// What both stages share during one run.
struct Run {
  const TrainingSet& data;
  const TrainConfig& config;
  const TrainFiles& files;
  const TrainProgress& progress;
  TrainingPlan plan;
  std::vector<torch::Tensor> neighbours;  ///< the clean clouds' k-NN; drawn views keep them
  OverlapTable overlaps;
  CurveWriter curve;
  Stopwatch clock;
  DescriptorModel model;

  internal::DescriptorNet& net() { return model.impl().net; }
  /// Logs a step; false when the caller asked to stop.
  bool log(const TrainStep& s) {
    curve.write(s);
    return !progress || progress(s);
  }
};

/// One stage-1 step: `per_batch` pairs from `pairs` (at `first`), their drawn views through the local
/// branch stacked (neighbour indices shift by each cloud's offset), the loss. Empty when no pair matched.
std::optional<LocalLoss> local_step(Run& run, const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                                    std::size_t first, Rng& rng) {
  const LocalStageConfig& c = run.config.local;
  std::vector<PairMatches> matches;
  std::vector<internal::NetInput> views;
  for (int k = 0; k < c.pairs_per_batch; ++k) {
    auto [a, b] = pairs[(first + std::size_t(k)) % pairs.size()];
    if (rng() & 1) std::swap(a, b);
    PairMatches m = match_pair(run.data.clouds[a], run.data.clouds[b], c, rng);
    if (m.anchors.size() < 2) continue;
    matches.push_back(std::move(m));
    views.push_back(draw_view(run.data.clouds[a], run.neighbours[a], run.config.augment, rng));
    views.push_back(draw_view(run.data.clouds[b], run.neighbours[b], run.config.augment, rng));
  }
  if (matches.empty()) return std::nullopt;
  std::vector<torch::Tensor> pts, cols, nbrs;
  std::vector<std::int64_t> offset;
  std::int64_t total = 0;
  for (const internal::NetInput& v : views) {
    pts.push_back(v.points);
    cols.push_back(v.colours);
    nbrs.push_back(v.neighbours + total);
    offset.push_back(total);
    total += v.points.size(0);
  }
  const auto out = run.net()->local(torch::cat(pts), torch::cat(cols), torch::cat(nbrs));
  std::vector<torch::Tensor> fa, fb, sa;
  for (std::size_t p = 0; p < matches.size(); ++p) {
    const torch::Tensor ia = torch::tensor(matches[p].anchors) + offset[2 * p];
    const torch::Tensor ib = torch::tensor(matches[p].matches) + offset[2 * p + 1];
    fa.push_back(out.descriptors.index_select(0, ia));
    fb.push_back(out.descriptors.index_select(0, ib));
    sa.push_back(out.saliency.index_select(0, ia));
  }
  return local_loss(fa, fb, sa, matches, c);
}

/// Stage 1 from epoch `from`; false when stopped.
bool local_stage(Run& run, int from, bool resume) {
  const LocalStageConfig& c = run.config.local;
  torch::optim::Adam optim =
      make_optimiser(run.net()->local->parameters(), c.learning_rate, run.config.weight_decay);
  if (resume && from > 0 && from < c.epochs)
    torch::load(optim, path_in(run.files.checkpoint_dir, "optimiser.pt"));
  const int steps = epoch_steps(run.plan.pairs.size(), c.pairs_per_batch, c.steps_per_epoch);
  for (int epoch = from; epoch < c.epochs; ++epoch) {
    run.net()->train();
    Rng rng = epoch_rng(run.config.seed, 1, epoch);
    std::vector<std::pair<std::size_t, std::size_t>> pairs = run.plan.pairs;
    std::shuffle(pairs.begin(), pairs.end(), rng);
    for (int step = 0; step < steps; ++step) {
      const std::optional<LocalLoss> loss =
          local_step(run, pairs, std::size_t(step) * std::size_t(c.pairs_per_batch), rng);
      if (!loss) continue;
      optim.zero_grad();
      loss->total.backward();
      optim.step();
      if (!run.log({1, epoch, step, steps, loss->total.item<double>(), loss->tuple, loss->saliency,
                    loss->accuracy, run.clock.elapsed_ms() / 1e3}))
        return false;
    }
    save_checkpoint(run.files, run.model, optim, {1, epoch + 1});
  }
  return true;
}

struct QuadrupletLoss {
  torch::Tensor total, first, second;
  bool hit = false;  ///< the query's nearest of positives and negatives is a positive
};

/// One stage-2 step: the tuple's drawn views through the frozen local branch, their keypoints stacked
/// through the global branch, and the lazy quadruplet loss (PointNetVLAD Eq. 4) on squared distances.
QuadrupletLoss global_step(Run& run, const Tuple& t, Rng& rng) {
  const GlobalStageConfig& c = run.config.global;
  std::vector<std::size_t> members{t.query};
  members.insert(members.end(), t.positives.begin(), t.positives.end());
  members.insert(members.end(), t.negatives.begin(), t.negatives.end());
  members.push_back(t.other);
  std::vector<torch::Tensor> feats, offs, nbrs;
  std::vector<std::int64_t> sizes;
  std::int64_t stacked = 0;
  for (const std::size_t i : members) {
    const internal::NetInput v = draw_view(run.data.clouds[i], run.neighbours[i], run.config.augment, rng);
    internal::LocalBranchImpl::Output local;
    {
      torch::NoGradGuard no_grad;
      local = run.net()->local(v.points, v.colours, v.neighbours);
    }
    const internal::KeypointSelection kp = internal::select_keypoints(v, local.saliency, run.config.net);
    const internal::GlobalInput gi = internal::global_input(v, local.features, kp, run.config.net);
    feats.push_back(gi.features);
    offs.push_back(gi.offsets);
    nbrs.push_back(gi.neighbours + stacked);
    sizes.push_back(gi.features.size(0));
    stacked += sizes.back();
  }
  const torch::Tensor g = run.net()->global(torch::cat(feats), torch::cat(offs), torch::cat(nbrs), sizes);
  const auto sq = [&](std::size_t x, std::size_t y) {
    return (g[std::int64_t(x)] - g[std::int64_t(y)]).pow(2).sum();
  };
  const std::size_t first_negative = 1 + std::size_t(c.positives), other = members.size() - 1;
  std::vector<torch::Tensor> dp, dn, dother;
  for (std::size_t i = 1; i < first_negative; ++i) dp.push_back(sq(0, i));
  for (std::size_t i = first_negative; i < other; ++i) {
    dn.push_back(sq(0, i));
    dother.push_back(sq(other, i));
  }
  QuadrupletLoss l;
  const torch::Tensor delta_p = torch::stack(dp).min();
  l.first = torch::relu(c.margin1 + delta_p - torch::stack(dn)).max();
  l.second = torch::relu(c.margin2 + delta_p - torch::stack(dother)).max();
  l.total = l.first + l.second;
  l.hit = delta_p.item<double>() < torch::stack(dn).min().item<double>();
  return l;
}

/// Stage 2 from epoch `from`; false when stopped. A stage 2 that starts afresh starts from the seed's
/// global branch, whatever the checkpoint holds (stage 1 never changes it, so this only matters when
/// stage 2 is redone from a stage-1 model).
bool global_stage(Run& run, int from, bool resume) {
  const GlobalStageConfig& c = run.config.global;
  internal::DescriptorNet& n = run.net();
  if (from == 0) {
    const DescriptorModel initial(run.config.net, run.config.seed);
    copy_weights(*initial.impl().net->global, *n->global);
  }
  for (auto& p : n->local->parameters()) p.set_requires_grad(false);
  torch::optim::Adam optim =
      make_optimiser(n->global->parameters(), c.learning_rate, run.config.weight_decay);
  if (resume && from > 0) torch::load(optim, path_in(run.files.checkpoint_dir, "optimiser.pt"));
  const int steps = epoch_steps(run.plan.queries.size(), 1, c.steps_per_epoch);
  for (int epoch = from; epoch < c.epochs; ++epoch) {
    n->global->train();
    n->local->eval();  // frozen: batch norm at its running statistics
    Rng rng = epoch_rng(run.config.seed, 2, epoch);
    std::vector<std::size_t> queries = run.plan.queries;
    std::shuffle(queries.begin(), queries.end(), rng);
    for (int step = 0; step < steps; ++step) {
      const Tuple t = draw_tuple(run.data, run.overlaps, queries[std::size_t(step)], c, rng);
      if (t.positives.empty()) continue;  // no other negative fits this draw
      const QuadrupletLoss loss = global_step(run, t, rng);
      optim.zero_grad();
      loss.total.backward();
      optim.step();
      if (!run.log({2, epoch, step, steps, loss.total.item<double>(), loss.first.item<double>(),
                    loss.second.item<double>(), loss.hit ? 1.0 : 0.0, run.clock.elapsed_ms() / 1e3}))
        return false;
    }
    save_checkpoint(run.files, run.model, optim, {2, epoch + 1});
  }
  for (auto& p : n->local->parameters()) p.set_requires_grad(true);
  return true;
}

}  // namespace

TrainResult train(const TrainingSet& data, const TrainConfig& config, const TrainFiles& files, bool resume,
                  const TrainProgress& progress) {
  config.validate("train");
  for (const TrainingCloud& c : data.clouds)
    if (c.cloud.size() < std::size_t(config.net.k_local))
      throw InputError(c.name + ": a training cloud of " + std::to_string(c.cloud.size()) + " points");
  Run run{data,
          config,
          files,
          progress,
          plan_training(data, config),
          {},
          OverlapTable(data.overlaps),
          CurveWriter(files.curve_csv, resume),
          Stopwatch(),
          DescriptorModel(config.net, config.seed)};
  if (config.local.epochs > 0 && run.plan.pairs.empty())
    throw InputError("train: no pair of clouds overlaps by " + std::to_string(config.local.min_overlap) +
                     " to " + std::to_string(config.local.max_overlap) + " (stage 1 has nothing to learn)");
  if (config.global.epochs > 0 && run.plan.queries.empty())
    throw InputError("train: no cloud has " + std::to_string(config.global.positives) +
                     " positives and enough negatives (stage 2 has nothing to learn)");
  Position at;
  if (!resume && !files.init_model.empty()) {
    const DescriptorModel init = DescriptorModel::load(files.init_model);
    if (!same_layers(init.config(), config.net))
      throw InputError(files.init_model + ": the model's network shape differs from this run's");
    copy_weights(*init.impl().net, *run.model.impl().net);
  }
  if (resume) {
    at = read_position(files.checkpoint_dir);
    DescriptorModel saved = DescriptorModel::load(path_in(files.checkpoint_dir, "model.pt"));
    if (!(saved.config() == config.net))
      throw InputError(files.checkpoint_dir + ": the checkpoint's network shape differs from this run's");
    run.model = std::move(saved);
  }
  for (const TrainingCloud& c : data.clouds)
    run.neighbours.push_back(internal::knn(c.cloud.points, config.net.k_local));
  if (at.stage == 1) {
    if (!local_stage(run, at.epochs_done, resume)) return {std::move(run.model), false};
    at = {2, 0};
  }
  if (!global_stage(run, at.epochs_done, resume)) return {std::move(run.model), false};
  run.net()->eval();
  return {std::move(run.model), true};
}

}  // namespace fdslam::place
