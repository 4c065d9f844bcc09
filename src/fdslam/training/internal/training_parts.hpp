#pragma once
// The parts of the descriptor network's training (training.hpp) that its files share: drawing views and
// tuples (sampling.cpp), the two stages' losses (losses.cpp) and checkpoints (checkpoints.cpp); the loop
// is training.cpp. Includes libtorch: only the training library's .cpp files include it.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdslam/place/internal/descriptor_net.hpp"
#include "fdslam/training/training.hpp"

namespace fdslam::place::training_internal {

using Rng = std::mt19937_64;

// ---- sampling.cpp ---------------------------------------------------------------------------------------

/// A drawn view of a training cloud as the network sees it: x' = R x + clip(N(0, sigma)) with
/// R = R_y(yaw) R_z R_y R_x (small tilts), and colour noise, as DH3D's augmentation.
internal::NetInput draw_view(const TrainingCloud& c, const torch::Tensor& neighbours, const AugmentConfig& a,
                             Rng& rng);

/// The anchors of a pair: points of a with a true match in b (nearest neighbour of a's point within the
/// positive radius, in a's frame), and the geometric distance of every anchor to every anchor's match.
struct PairMatches {
  std::vector<std::int64_t> anchors, matches;
  Eigen::MatrixXf distance;  ///< (anchors, matches) m
};
PairMatches match_pair(const TrainingCloud& a, const TrainingCloud& b, const LocalStageConfig& c, Rng& rng);

/// A stage-2 tuple: the query, its positives and negatives, and the other negative n*.
struct Tuple {
  std::size_t query = 0;
  std::vector<std::size_t> positives, negatives;
  std::size_t other = 0;
};
/// The query's positives and negatives drawn, and the other negative n* (PointNetVLAD): a negative of the
/// query and of every drawn negative. n* is drawn first and the negatives among its negatives, so small
/// data sets still make tuples. Empty positives mean the query cannot make one.
Tuple draw_tuple(const TrainingSet& d, const OverlapTable& m, std::size_t q, const GlobalStageConfig& c,
                 Rng& rng);

// ---- losses.cpp -----------------------------------------------------------------------------------------

struct LocalLoss {
  torch::Tensor total;
  double tuple = 0.0, saliency = 0.0, accuracy = 0.0;
};
/// Per pair, with D_ij = |f_i - g_j| over anchors i and their matches j (DH3D's form of PPFNet's N-tuple
/// loss): L = sum_pos D / #pos + w * sum_neg relu(margin - D) / #neg. The saliency learns matchability:
/// BCE(s_i, [the nearest descriptor of f_i among the g_j is a true match]).
LocalLoss local_loss(const std::vector<torch::Tensor>& fa, const std::vector<torch::Tensor>& fb,
                     const std::vector<torch::Tensor>& sa, const std::vector<PairMatches>& pairs,
                     const LocalStageConfig& c);

struct QuadrupletLoss {
  torch::Tensor total, first, second;
  bool hit = false;  ///< the query's nearest of positives and negatives is a positive
};
/// The lazy quadruplet loss (PointNetVLAD Eq. 4) on squared distances between the global descriptors `g`
/// of a tuple's `members` (query, its `positives` positives, the negatives, the other negative n* last).
QuadrupletLoss quadruplet_loss(const torch::Tensor& g, std::size_t positives, std::size_t members,
                               const GlobalStageConfig& c);

// ---- checkpoints.cpp ------------------------------------------------------------------------------------

/// Where a run is: the stage and the epochs of it done.
struct Position {
  int stage = 1;
  int epochs_done = 0;  ///< of that stage
};
/// Model, optimiser and position into files.checkpoint_dir, each through a temporary and a rename.
void save_checkpoint(const TrainFiles& files, const DescriptorModel& model, const torch::optim::Adam& optim,
                     const Position& at);
/// InputError naming the file when there is no checkpoint or it is malformed.
Position read_position(const std::string& dir);
std::string path_in(const std::string& dir, const char* name);
torch::optim::Adam make_optimiser(std::vector<torch::Tensor> params, double lr, double weight_decay);
/// The per-epoch random stream: the same for a run and for a run resumed at that epoch.
Rng epoch_rng(std::uint64_t seed, int stage, int epoch);

/// The loss curve, one CSV row per step (nothing for an empty path).
class CurveWriter {
 public:
  CurveWriter(const std::string& path, bool append);
  void write(const TrainStep& s);

 private:
  std::ofstream out_;
};

}  // namespace fdslam::place::training_internal
