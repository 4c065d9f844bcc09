// A training run's state on disk (model, optimiser, position) and its loss curve.
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/training/internal/training_parts.hpp"

namespace fdslam::place::training_internal {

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

Rng epoch_rng(std::uint64_t seed, int stage, int epoch) {
  std::seed_seq s{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(stage), std::uint32_t(epoch)};
  return Rng(s);
}

CurveWriter::CurveWriter(const std::string& path, bool append) {
  if (path.empty()) return;
  const bool exists = append && std::filesystem::exists(path);
  out_.open(path, append ? std::ios::app : std::ios::trunc);
  if (!out_) throw InputError(path + ": cannot write the loss curve");
  if (!exists) out_ << "stage,epoch,step,loss,main_loss,second_loss,accuracy,seconds\n";
}

void CurveWriter::write(const TrainStep& s) {
  if (!out_.is_open()) return;
  out_ << s.stage << ',' << s.epoch << ',' << s.step << ',' << s.loss << ',' << s.main_loss << ','
       << s.second_loss << ',' << s.accuracy << ',' << s.seconds << '\n';
  out_.flush();
}

}  // namespace fdslam::place::training_internal
