// fdslam train --data DIR --out MODEL: trains the descriptor network (place/training.hpp) on fragment data
// sets written by `fdslam dataset`, with a progress bar, a loss curve, checkpoints and --resume.
#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <memory>
#include <ostream>
#include <sstream>

#include "fdslam/app/command.hpp"
#include "fdslam/app/progress.hpp"
#include "fdslam/core/error.hpp"
#include "fdslam/place_eval/fragment_dataset.hpp"
#include "fdslam/training/training.hpp"

namespace fdslam::app {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_interrupt(int) {
  g_stop = true;
}

std::string duration(double s) {
  std::ostringstream o;
  if (s >= 3600)
    o << int(s / 3600) << "h" << int(std::fmod(s, 3600) / 60) << "m";
  else if (s >= 60)
    o << int(s / 60) << "m" << int(std::fmod(s, 60)) << "s";
  else
    o << int(s) << "s";
  return o.str();
}

class TrainCommand : public Command {
 public:
  explicit TrainCommand(CLI::App& app) {
    sub_ = app.add_subcommand(
        "train",
        "Train the place-recognition descriptors on `fdslam dataset` folders: stage 1 the local branch "
        "(N-tuple loss on co-visible cloud pairs), stage 2 the global branch (lazy quadruplet loss)");
    sub_->add_option("--data", data_, "Fragment data-set folders (index.json, clouds/)")->required();
    sub_->add_option("--out", out_, "Model file to write when training ends")->required();
    sub_->add_option("--checkpoints", checkpoints_,
                     "Folder of the checkpoint written after every epoch (default: OUT.checkpoints)");
    sub_->add_option("--curve", curve_, "Loss curve, one CSV row per step (default: OUT.loss.csv)");
    sub_->add_flag("--resume", resume_, "Go on from the checkpoint (same data and settings)");
    sub_->add_option("--init", init_, "Start from this model's weights (fine-tuning; a fresh optimiser)")
        ->check(CLI::ExistingFile)
        ->excludes("--resume");
    seed_opt_ = sub_->add_option("--seed", seed_, "Seed of weights, draws and augmentation (default 1)");
    local_opt_ = sub_->add_option("--local-epochs", local_epochs_, "Stage 1 epochs (default 20)")
                     ->check(non_negative_number());
    global_opt_ = sub_->add_option("--global-epochs", global_epochs_, "Stage 2 epochs (default 20)")
                      ->check(non_negative_number());
  }
  CLI::App* subcommand() const override { return sub_; }

  void apply_flags(AppConfig& c) const override {
    if (seed_opt_->count()) c.train.seed = seed_;
    if (local_opt_->count()) c.train.local.epochs = local_epochs_;
    if (global_opt_->count()) c.train.global.epochs = global_epochs_;
  }

  int run(const AppConfig& config, std::ostream& out) override {
    config.train.validate("train");
    const place::TrainingSet data = eval::load_training_set(data_);
    const place::TrainingPlan plan = place::plan_training(data, config.train);
    out << "training on " << data.clouds.size() << " clouds of " << data_.size()
        << " data set(s): " << plan.pairs.size() << " pairs for stage 1, " << plan.queries.size()
        << " queries for stage 2" << std::endl;
    const place::TrainFiles files{checkpoints_.empty() ? out_ + ".checkpoints" : checkpoints_,
                                  curve_.empty() ? out_ + ".loss.csv" : curve_, init_};
    const int batch = config.train.local.pairs_per_batch;
    const double total_steps =
        double(config.train.local.epochs) *
            place::epoch_steps(plan.pairs.size(), batch, config.train.local.steps_per_epoch) +
        double(config.train.global.epochs) *
            place::epoch_steps(plan.queries.size(), 1, config.train.global.steps_per_epoch);
    g_stop = false;
    const auto previous = std::signal(SIGINT, on_interrupt);
    std::unique_ptr<ProgressBar> bar;
    int bar_stage = -1, bar_epoch = -1;
    double done_steps = 0, first_seconds = -1, loss_avg = 0, acc_avg = 0;
    const auto progress = [&](const place::TrainStep& s) {
      if (s.stage != bar_stage || s.epoch != bar_epoch) {
        if (bar) bar->finish();
        const int epochs = s.stage == 1 ? config.train.local.epochs : config.train.global.epochs;
        bar = std::make_unique<ProgressBar>("stage " + std::to_string(s.stage) + " epoch " +
                                                std::to_string(s.epoch + 1) + "/" + std::to_string(epochs),
                                            std::size_t(s.steps_in_epoch));
        bar_stage = s.stage;
        bar_epoch = s.epoch;
        loss_avg = s.loss;
        acc_avg = s.accuracy;
      }
      loss_avg = 0.9 * loss_avg + 0.1 * s.loss;  // smoothed for the bar; the CSV has every step
      acc_avg = 0.9 * acc_avg + 0.1 * s.accuracy;
      ++done_steps;
      if (first_seconds < 0) first_seconds = s.seconds;
      const double rate = done_steps > 1 ? (done_steps - 1) / std::max(1e-9, s.seconds - first_seconds) : 0;
      std::ostringstream extra;
      extra.precision(3);
      extra << "loss " << loss_avg << " acc " << acc_avg << " " << rate << " steps/s";
      if (rate > 0 && !resume_) extra << " ETA " << duration((total_steps - done_steps) / rate);
      bar->update(std::size_t(s.step + 1), extra.str());
      return !g_stop.load();
    };
    place::TrainResult result = [&] {
      try {
        return place::train(data, config.train, files, resume_, progress);
      } catch (...) {
        std::signal(SIGINT, previous);
        throw;
      }
    }();
    std::signal(SIGINT, previous);
    if (bar) bar->finish();
    if (!result.finished) {
      out << "interrupted: the last finished epoch is in " << files.checkpoint_dir
          << "; go on with the same command and --resume (no model written to " << out_ << ")\n";
      return 130;
    }
    const std::string tmp = out_ + ".tmp";
    result.model.save(tmp);
    std::filesystem::rename(tmp, out_);
    out << "wrote " << out_ << " (" << result.model.parameter_count() << " weights); loss curve "
        << files.curve_csv << "\n";
    return 0;
  }

 private:
  CLI::App* sub_ = nullptr;
  std::vector<std::string> data_;
  std::string out_, checkpoints_, curve_;
  bool resume_ = false;
  std::string init_;
  std::uint64_t seed_ = 1;
  int local_epochs_ = 20, global_epochs_ = 20;
  CLI::Option *seed_opt_ = nullptr, *local_opt_ = nullptr, *global_opt_ = nullptr;
};

}  // namespace

std::unique_ptr<Command> make_train_command(CLI::App& app) {
  return std::make_unique<TrainCommand>(app);
}

}  // namespace fdslam::app
