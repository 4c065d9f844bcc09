// Two-stage training of the descriptor network (training.hpp): the loop. Its parts are in
// internal/training_parts.hpp.
#include "fdslam/training/training.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "fdslam/core/error.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/training/internal/training_parts.hpp"
#include "fdslam/training/training_fields.hpp"

namespace fdslam::place {

using namespace training_internal;  // NOLINT: the loop is written in its parts' terms

void TrainConfig::validate(const std::string& what) const {
  validate_fields(what, *this);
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
  return quadruplet_loss(g, std::size_t(c.positives), members.size(), c);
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
