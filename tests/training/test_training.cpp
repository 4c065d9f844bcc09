#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "fdslam/core/error.hpp"
#include "fdslam/training/training.hpp"
#include "place/place_test_util.hpp"
#include "test_data.hpp"

namespace fdslam::place {
namespace {

using map::testing::AnalyticScene;

/// A network small enough to train in seconds.
NetConfig tiny_net() {
  NetConfig c;
  c.k_local = 8;
  c.local_dim = 32;
  c.keypoints = 32;
  c.nms_radius = 0.03f;
  c.k_global = 8;
  c.global_hidden = 32;
  c.vlad_dim = 16;
  c.clusters = 8;
  c.global_dim = 32;
  return c;
}

/// Views of the scene from eyes on an arc, each fused alone and kept in its camera's frame; neighbours on
/// the arc overlap.
void add_views(const AnalyticScene& scene, int sequence, int views, TrainingSet& set) {
  CloudConfig cloud;
  cloud.max_points = 600;
  cloud.min_leaf = 0.01;
  const std::size_t first = set.clouds.size();
  for (int i = 0; i < views; ++i) {
    const double a = -0.3 + 0.6 * i / std::max(1, views - 1);
    const Vec3 eye = scene.centre + Vec3(std::sin(a), 0.1, -std::cos(a)) * 0.9;
    const Pose T_world_camera = map::testing::look_at(eye, scene.centre);
    const auto volume = testing::fused_scene(scene, {eye});
    TrainingCloud c;
    c.cloud = transformed(extract_cloud(volume, cloud).cloud, T_world_camera.inverse());
    c.T_world_cloud = T_world_camera;
    c.sequence = sequence;
    c.name = "view " + std::to_string(i);
    set.clouds.push_back(std::move(c));
  }
  for (int i = 0; i < views; ++i)
    for (int j = i + 1; j < views; ++j) {
      const double o = j == i + 1 ? 0.8 : 0.02;  // as the co-visibility test would rate them
      set.overlaps.push_back({first + std::size_t(i), first + std::size_t(j), o, o});
    }
}

TrainConfig tiny_config() {
  TrainConfig c;
  c.net = tiny_net();
  c.local.pairs_per_batch = 2;
  c.local.anchors = 64;
  c.local.positive_radius = 0.02;
  c.local.negative_radius = 0.06;
  c.global.positives = 1;
  c.global.negatives = 2;
  c.global.same_sequence_negatives = 1;
  c.local.learning_rate = 2e-3;
  c.global.learning_rate = 2e-3;
  c.augment = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};  // the tiny runs learn the clouds as they are
  return c;
}

double mean_loss(const std::vector<TrainStep>& steps, int stage, bool first, std::size_t n) {
  std::vector<double> v;
  for (const TrainStep& s : steps)
    if (s.stage == stage) v.push_back(s.loss);
  EXPECT_GE(v.size(), 2 * n);
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += first ? v[i] : v[v.size() - 1 - i];
  return sum / double(n);
}

class Training : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new TrainingSet;
    add_views(AnalyticScene{}, 0, 5, *data_);
    AnalyticScene flat;
    flat.has_sphere = false;
    add_views(flat, 1, 5, *data_);
  }
  static void TearDownTestSuite() { delete data_; }
  static TrainingSet* data_;
};
TrainingSet* Training::data_ = nullptr;

TEST_F(Training, PlansPairsAndQueriesFromTheOverlaps) {
  const TrainConfig c = tiny_config();
  const TrainingPlan plan = plan_training(*data_, c);
  EXPECT_EQ(plan.pairs.size(), 8u);  // neighbours on each arc
  EXPECT_EQ(plan.queries.size(), 10u);
  EXPECT_EQ(epoch_steps(8, 3, 0), 3);
  EXPECT_EQ(epoch_steps(8, 3, 2), 2);
}

TEST_F(Training, BothStagesLowerTheirLoss) {
  fdslam::testing::TempDir tmp;
  TrainConfig c = tiny_config();
  c.local.epochs = 20;
  c.global.epochs = 10;
  std::vector<TrainStep> steps;
  const TrainResult r =
      train(*data_, c, {tmp / "ckpt", tmp / "curve.csv", ""}, false, [&](const TrainStep& s) {
        steps.push_back(s);
        return true;
      });
  ASSERT_TRUE(r.finished);
  const double local_first = mean_loss(steps, 1, true, 4), local_last = mean_loss(steps, 1, false, 4);
  EXPECT_LT(local_last, 0.9 * local_first) << local_first << " -> " << local_last;
  const double global_first = mean_loss(steps, 2, true, 5), global_last = mean_loss(steps, 2, false, 5);
  EXPECT_LT(global_last, 0.9 * global_first) << global_first << " -> " << global_last;
  std::cout << "loss, first steps -> last steps: stage 1 " << local_first << " -> " << local_last
            << ", stage 2 " << global_first << " -> " << global_last << "\n";
  // The curve has a header and a row per step; the checkpoint is the last epoch of stage 2.
  std::ifstream csv(tmp / "curve.csv");
  std::string line;
  std::size_t rows = 0;
  std::getline(csv, line);
  EXPECT_EQ(line, "stage,epoch,step,loss,main_loss,second_loss,accuracy,seconds");
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, steps.size());
  std::ifstream position(tmp / "ckpt/position.json");
  std::getline(position, line);
  EXPECT_EQ(line, R"({"epochs_done":10,"stage":2})");
}

TEST_F(Training, AnInterruptedRunResumesToTheSameModel) {
  fdslam::testing::TempDir tmp;
  TrainConfig c = tiny_config();
  c.local.epochs = 3;
  c.global.epochs = 2;
  const TrainResult straight = train(*data_, c, {tmp / "a", "", ""}, false);
  ASSERT_TRUE(straight.finished);
  // Stopped in the second epoch of stage 1: the checkpoint keeps epoch 1; a resume redoes epoch 2 on.
  int calls = 0;
  const TrainResult stopped =
      train(*data_, c, {tmp / "b", "", ""}, false, [&](const TrainStep& s) { return ++calls, s.epoch < 1; });
  EXPECT_FALSE(stopped.finished);
  const TrainResult resumed = train(*data_, c, {tmp / "b", "", ""}, true);
  ASSERT_TRUE(resumed.finished);
  for (const TrainingCloud& cloud : {data_->clouds[0], data_->clouds[7]}) {
    const CloudDescriptors x = straight.model.describe(cloud.cloud), y = resumed.model.describe(cloud.cloud);
    EXPECT_LT((x.global - y.global).norm(), 1e-4f);
    ASSERT_EQ(x.local.rows(), y.local.rows());
    EXPECT_LT((x.local - y.local).norm(), 1e-3f);
  }
}

TEST_F(Training, AFineTuningRunStartsFromTheGivenModel) {
  fdslam::testing::TempDir tmp;
  TrainConfig c = tiny_config();
  c.local.epochs = 3;
  c.global.epochs = 0;
  const TrainResult trained = train(*data_, c, {tmp / "a", "", ""}, false);
  trained.model.save(tmp / "trained.pt");
  // No epoch to run: the local branch is the given model's; a fresh seed's differs from it.
  c.local.epochs = 0;
  const TrainResult started = train(*data_, c, {tmp / "b", "", tmp / "trained.pt"}, false);
  const TrainResult fresh = train(*data_, c, {tmp / "c", "", ""}, false);
  const CloudDescriptors x = trained.model.describe(data_->clouds[3].cloud),
                         y = started.model.describe(data_->clouds[3].cloud),
                         z = fresh.model.describe(data_->clouds[3].cloud);
  ASSERT_EQ(x.local.rows(), y.local.rows());
  EXPECT_LT((x.local - y.local).norm(), 1e-5f);
  EXPECT_GT((x.local - z.local).norm(), 1e-2f);
  // What the global branch sees is not a layer shape: a run over every point may start from it.
  TrainConfig every = c;
  every.net.global_on_keypoints = false;
  const TrainResult every_started = train(*data_, every, {tmp / "e", "", tmp / "trained.pt"}, false);
  EXPECT_EQ(every_started.model.config(), every.net);
  EXPECT_LT((every_started.model.describe(data_->clouds[3].cloud).local - x.local).norm(), 1e-5f);
  TrainConfig other = c;
  other.net.local_dim = c.net.local_dim / 2;
  try {
    train(*data_, other, {tmp / "d", "", tmp / "trained.pt"}, false);
    FAIL() << "started from a model of another shape";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trained.pt: the model's network shape differs"), std::string::npos)
        << e.what();
  }
}

TEST_F(Training, NamesWhatItCannotTrainOn) {
  fdslam::testing::TempDir tmp;
  TrainConfig c = tiny_config();
  TrainingSet none = *data_;
  none.overlaps.clear();
  EXPECT_THROW(train(none, c, {tmp / "x", "", ""}, false), InputError);
  try {
    train(*data_, c, {tmp / "missing", "", ""}, true);
    FAIL() << "resumed without a checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no checkpoint to resume from"), std::string::npos) << e.what();
  }
  c.local.negative_radius = c.local.positive_radius;
  EXPECT_THROW(c.validate("train"), InputError);
}

}  // namespace
}  // namespace fdslam::place
