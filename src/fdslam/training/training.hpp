#pragma once
// Training the descriptor network (descriptor_model.hpp) in FD-SLAM's two stages:
//  1. the local branch (descriptors and saliency) on pairs of co-visible clouds with the N-tuple loss
//     (Deng et al., PPFNet, CVPR 2018) in DH3D's form, and a matchability loss for the saliency;
//  2. the global branch, the local one frozen, on tuples (query, positives, negatives, other negative) with
//     the lazy quadruplet loss (Uy & Lee, PointNetVLAD, CVPR 2018).
// The data are clouds with ground-truth poses and their pairwise co-visibility (eval::load_fragments reads
// `fdslam dataset`'s output). libtorch stays inside place; this header does not include it.
//
// Thread-safety: train() is a long blocking call; it uses libtorch's thread pool (set_inference_threads).
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fdslam/core/types.hpp"
#include "fdslam/place/descriptor_model.hpp"
#include "fdslam/place/point_cloud.hpp"

namespace fdslam::place {

/// One training cloud: points in its own frame, the frame's ground-truth pose, and its sequence (clouds of
/// different sequences never share view).
struct TrainingCloud {
  ColouredCloud cloud;
  Pose T_world_cloud;
  int sequence = 0;
  std::string name;  ///< for messages
};

/// Co-visibility of clouds a and b (indices, same sequence): the fraction of a's view seen from b and back.
struct TrainingOverlap {
  std::size_t a = 0, b = 0;
  double a_in_b = 0.0, b_in_a = 0.0;
};

struct TrainingSet {
  std::vector<TrainingCloud> clouds;
  std::vector<TrainingOverlap> overlaps;  ///< pairs absent here have no overlap
};

/// The larger of the two overlaps of any two clouds (0 for a pair the list does not have).
class OverlapTable {
 public:
  explicit OverlapTable(const std::vector<TrainingOverlap>& overlaps);
  double operator()(std::size_t a, std::size_t b) const;

 private:
  std::map<std::pair<std::size_t, std::size_t>, double> larger_;  ///< by (min, max) index
};

/// Random rigid motion and noise applied to every cloud each time it is drawn (DH3D's augmentation, scaled
/// to our point spacing).
struct AugmentConfig {
  double yaw = 0.785;           ///< rad; rotation about the camera's vertical (y) axis, uniform in ±yaw
  double tilt_sigma = 0.06;     ///< rad; per-axis small rotation, Gaussian (DH3D: 0.06)
  double tilt_clip = 0.18;      ///< rad; ... clipped here (DH3D: 0.18)
  double jitter_sigma = 0.004;  ///< m; per-coordinate Gaussian noise
  double jitter_clip = 0.01;    ///< m; ... clipped here
  double colour_sigma = 0.03;   ///< per-channel Gaussian colour noise (clamped to [0, 1])
};

/// Stage 1: the local branch.
struct LocalStageConfig {
  int epochs = 20;                ///< passes over the training pairs
  int pairs_per_batch = 6;        ///< cloud pairs per step (FD-SLAM: 6)
  int steps_per_epoch = 0;        ///< at most this many steps, drawn afresh each epoch (0: all pairs)
  int anchors = 256;              ///< points of the first cloud with a true match, per pair
  double min_overlap = 0.3;       ///< a pair is used when its larger overlap is in [min, max]
  double max_overlap = 0.95;      ///< ... (above: two near-identical views teach little)
  double positive_radius = 0.06;  ///< m; a candidate this close to the anchor's true place is positive
  double negative_radius = 0.2;   ///< m; ... this far is negative (between: ignored)
  double margin = 1.0;            ///< negative distances below it are penalised (DH3D: 1.0)
  double negative_weight = 5.0;   ///< weight of the negative term (DH3D: 5)
  double saliency_weight = 0.2;   ///< weight of the matchability loss (DH3D's detector weight: 0.2)
  double learning_rate = 5e-4;    ///< Adam (DH3D: 5e-4)
};

/// Stage 2: the global branch with the local branch frozen.
struct GlobalStageConfig {
  int epochs = 20;                  ///< passes over the queries
  int steps_per_epoch = 0;          ///< at most this many queries, drawn afresh each epoch (0: all)
  int positives = 2;                ///< per tuple (PointNetVLAD, FD-SLAM: 2)
  int negatives = 4;                ///< per tuple (FD-SLAM: 4)
  int same_sequence_negatives = 2;  ///< of them drawn from the query's sequence where it has any (hard)
  double positive_overlap = 0.4;    ///< a positive shares view: larger overlap >= this (alpha)
  double negative_overlap = 0.05;   ///< a negative: larger overlap below this
  double margin1 = 0.5;             ///< lazy quadruplet margins (PointNetVLAD: 0.5, 0.2)
  double margin2 = 0.2;
  double learning_rate = 5e-4;  ///< Adam (DH3D: 5e-4)
};

struct TrainConfig {
  NetConfig net;
  LocalStageConfig local;
  GlobalStageConfig global;
  AugmentConfig augment;
  double weight_decay = 1e-5;  ///< L2 on the weights (DH3D: 1e-5)
  std::uint64_t seed = 1;      ///< weights, draws and augmentation; a resumed run continues the same draws

  /// Throws InputError naming `what` and the field for values that cannot work.
  void validate(const std::string& what) const;
};

/// One logged step.
struct TrainStep {
  int stage = 1;  ///< 1 local, 2 global
  int epoch = 0;  ///< from 0
  int step = 0;   ///< within the epoch, from 0
  int steps_in_epoch = 0;
  double loss = 0.0;
  double main_loss = 0.0;    ///< stage 1: the N-tuple loss; stage 2: the quadruplet's first term
  double second_loss = 0.0;  ///< stage 1: the saliency loss; stage 2: the quadruplet's second term
  double accuracy = 0.0;     ///< stage 1: anchors whose nearest descriptor is a true match; stage 2:
                             ///< tuples whose nearest cloud is a positive
  double seconds = 0.0;      ///< since the run (or the resumed run) started
};

/// Where a run keeps its state: `checkpoint` (model, optimiser and position, written after every epoch) and
/// `curve` (one CSV row per step, appended). A resumed run reads the checkpoint and goes on from the epoch
/// after it.
struct TrainFiles {
  std::string checkpoint_dir;
  std::string curve_csv;
  std::string init_model;  ///< a model whose weights a fresh run starts from (fine-tuning); empty: the seed's
};

/// Called after every step; return false to stop (the last full epoch stays in the checkpoint).
using TrainProgress = std::function<bool(const TrainStep&)>;

/// The pairs stage 1 uses and the queries stage 2 uses (a query has enough positives and negatives).
struct TrainingPlan {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::vector<std::size_t> queries;
};
TrainingPlan plan_training(const TrainingSet& data, const TrainConfig& config);
/// Steps of an epoch over `items` taken `per_step` at a time, capped at steps_per_epoch (0: no cap).
int epoch_steps(std::size_t items, int per_step, int steps_per_epoch);

struct TrainResult {
  DescriptorModel model;
  bool finished = false;  ///< false: the progress callback stopped the run (the model is mid-training)
};

/// Trains both stages (or continues a run from `files.checkpoint_dir` when `resume`) and returns the model.
/// Throws InputError for a training set with no usable pair or query, or for a checkpoint that does not
/// match `config`.
TrainResult train(const TrainingSet& data, const TrainConfig& config, const TrainFiles& files, bool resume,
                  const TrainProgress& progress = {});

}  // namespace fdslam::place
