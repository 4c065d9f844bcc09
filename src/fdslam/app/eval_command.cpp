// fdslam eval ate|rpe|recon: trajectory and reconstruction error, as text or JSON.
#include <cmath>
#include <iomanip>
#include <ostream>

#include "fdslam/app/command.hpp"
#include "fdslam/io/ply.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/session/eval_json.hpp"

namespace fdslam::app {

using session::format_stats;
using session::to_json;
namespace {

struct Outputs {
  bool json = false;
  std::string json_file;
  void add_to(CLI::App& sub) {
    sub.add_flag("--json", json, "Print the result as JSON instead of text");
    sub.add_option("--save-json", json_file, "Also write the JSON result to this file");
  }
  void emit(const nlohmann::json& j, const std::string& text, std::ostream& out) const {
    out << (json ? j.dump(2) + "\n" : text);
    if (!json_file.empty()) io::write_text_file(json_file, j.dump(2) + "\n");
  }
};

class EvalCommand : public Command {
 public:
  explicit EvalCommand(CLI::App& app) {
    eval_ = app.add_subcommand("eval", "Evaluate a trajectory (ATE, RPE) or a reconstruction")
                ->require_subcommand(1);
    add_ate();
    add_rpe();
    add_recon();
  }
  CLI::App* subcommand() const override { return eval_; }

  void apply_flags(AppConfig& c) const override {
    if (max_diff_opt_->count()) c.ate.max_time_difference = max_diff_;
    if (ate_offset_opt_->count()) c.ate.offset = ate_offset_;
    if (ate_scale_opt_->count()) c.ate.scale = ate_scale_;
    if (estimate_scale_) c.ate.estimate_scale = true;
    if (delta_opt_->count()) c.rpe.delta = delta_;
    if (unit_opt_->count()) c.rpe.unit = eval::parse_delta_unit(unit_);
    if (rpe_offset_opt_->count()) c.rpe.offset = rpe_offset_;
    if (rpe_scale_opt_->count()) c.rpe.scale = rpe_scale_;
    if (samples_opt_->count()) c.recon.samples = samples_;
    if (threshold_opt_->count()) c.recon.completeness_threshold = threshold_;
  }

  int run(const AppConfig& config, std::ostream& out) override {
    if (ate_->parsed()) return run_ate(config.ate, out);
    if (rpe_->parsed()) return run_rpe(config.rpe, out);
    return run_recon(config, out);
  }

 private:
  void add_ate() {
    ate_ = eval_->add_subcommand("ate", "Absolute trajectory error (TUM evaluate_ate.py semantics)");
    ate_->add_option("GROUNDTRUTH", gt_path_, "Ground-truth trajectory, TUM format")->required();
    ate_->add_option("ESTIMATE", est_path_, "Estimated trajectory, TUM format")->required();
    max_diff_opt_ = ate_->add_option("--max-difference", max_diff_,
                                     "Max. timestamp difference for matching (s, default 0.02)");
    ate_offset_opt_ =
        ate_->add_option("--offset", ate_offset_, "Time offset added to the estimate (s, default 0)");
    ate_scale_opt_ =
        ate_->add_option("--scale", ate_scale_, "Scale factor applied to the estimate (default 1)");
    ate_->add_flag("--estimate-scale", estimate_scale_,
                   "Align with a similarity transform (Umeyama), e.g. monocular");
    ate_->add_option("--save-aligned", aligned_path_, "Write the aligned estimate (TUM format) to this file");
    ate_out_.add_to(*ate_);
  }
  void add_rpe() {
    rpe_ = eval_->add_subcommand(
        "rpe", "Relative pose error with a fixed delta (TUM evaluate_rpe.py --fixed_delta)");
    rpe_->add_option("GROUNDTRUTH", gt_path_, "Ground-truth trajectory, TUM format")->required();
    rpe_->add_option("ESTIMATE", est_path_, "Estimated trajectory, TUM format")->required();
    delta_opt_ = rpe_->add_option("--delta", delta_, "Pair spacing (default 1)")->check(positive_number());
    unit_opt_ = rpe_->add_option("--delta-unit", unit_,
                                 "Unit of --delta: s (seconds, default), f (frames), m (metres)")
                    ->check(CLI::IsMember({"s", "f", "m"}));
    rpe_offset_opt_ =
        rpe_->add_option("--offset", rpe_offset_, "Time offset added to the estimate (s, default 0)");
    rpe_scale_opt_ =
        rpe_->add_option("--scale", rpe_scale_, "Scale factor applied to the estimate (default 1)");
    rpe_out_.add_to(*rpe_);
  }
  void add_recon() {
    recon_ = eval_->add_subcommand("recon",
                                   "Reconstruction error of a mesh/point cloud against a ground-truth mesh");
    recon_->add_option("RECONSTRUCTION", recon_path_, "Reconstructed mesh or point cloud (PLY)")->required();
    recon_->add_option("GROUNDTRUTH", gt_mesh_path_, "Ground-truth mesh (PLY)")->required();
    samples_opt_ =
        recon_->add_option("--samples", samples_, "Points sampled on each surface (default 200000)")
            ->check(positive_number());
    threshold_opt_ =
        recon_->add_option("--threshold", threshold_, "Completeness distance threshold (m, default 0.02)")
            ->check(positive_number());
    recon_
        ->add_option("--align", align_,
                     "GROUNDTRUTH ESTIMATE: trajectories (TUM format) whose ATE alignment moves the "
                     "reconstruction into the ground truth's frame first, as 'fdslam run' does (e.g. "
                     "out/run/groundtruth.txt out/run/trajectory.txt)")
        ->expected(2);
    recon_out_.add_to(*recon_);
  }

  int run_ate(const eval::AteConfig& config, std::ostream& out) const {
    const auto gt = io::read_tum_trajectory(gt_path_);
    const auto est = io::read_tum_trajectory(est_path_);
    const auto result = eval::evaluate_ate(gt, est, config);
    if (!aligned_path_.empty()) save_aligned(est, result, config.scale);
    std::ostringstream text;
    text << "ATE (absolute trajectory error, translation) over " << result.translation.count
         << " pose pairs, " << (config.estimate_scale ? "Sim(3)" : "SE(3)") << " alignment"
         << (config.estimate_scale ? ", scale " + std::to_string(result.T_groundtruth_estimate.scale) : "")
         << "\n"
         << format_stats(result.translation, "m");
    ate_out_.emit(to_json(result), text.str(), out);
    return 0;
  }

  void save_aligned(const std::vector<io::StampedPose>& est, const eval::AteResult& result,
                    double scale) const {
    const auto& a = result.T_groundtruth_estimate;
    std::vector<io::StampedPose> aligned = est;
    for (auto& p : aligned) {
      p.T_world_camera.translation() = a.apply(scale * p.T_world_camera.translation());
      p.T_world_camera.linear() = a.R * p.T_world_camera.linear();
    }
    io::write_tum_trajectory(aligned_path_, aligned);
  }

  int run_rpe(const eval::RpeConfig& config, std::ostream& out) const {
    const auto gt = io::read_tum_trajectory(gt_path_);
    const auto est = io::read_tum_trajectory(est_path_);
    const auto result = eval::evaluate_rpe(gt, est, config);
    std::ostringstream text;
    text << "RPE (relative pose error), delta " << config.delta << " " << eval::to_string(config.unit)
         << ", over " << result.translation.count << " pose pairs\n"
         << "translation:\n"
         << format_stats(result.translation, "m") << "rotation:\n"
         << format_stats(result.rotation, "deg", 180.0 / M_PI);
    rpe_out_.emit(to_json(result), text.str(), out);
    return 0;
  }

  int run_recon(const AppConfig& app_config, std::ostream& out) const {
    const eval::ReconstructionConfig& config = app_config.recon;
    auto recon = io::read_ply(recon_path_);
    std::ostringstream text;
    if (!align_.empty()) {
      const auto ate = eval::evaluate_ate(io::read_tum_trajectory(align_[0]),
                                          io::read_tum_trajectory(align_[1]), app_config.ate);
      recon = eval::aligned(std::move(recon), ate.T_groundtruth_estimate);
      text << "aligned by the ATE alignment of " << align_[1] << " to " << align_[0] << " (ATE rmse "
           << ate.translation.rmse << " m over " << ate.translation.count << " poses)\n";
    }
    const auto gt = io::read_ply(gt_mesh_path_);
    const auto result = eval::evaluate_reconstruction(recon, gt, config);
    text << "Reconstruction error (" << config.samples << " samples per surface)\n"
         << "accuracy (reconstruction -> ground truth):\n"
         << format_stats(result.accuracy, "m") << "coverage (ground truth -> reconstruction):\n"
         << format_stats(result.coverage, "m") << "  completeness " << std::fixed << std::setprecision(4)
         << result.completeness << " (fraction of ground truth within " << config.completeness_threshold
         << " m)\n";
    recon_out_.emit(to_json(result), text.str(), out);
    return 0;
  }

  CLI::App *eval_ = nullptr, *ate_ = nullptr, *rpe_ = nullptr, *recon_ = nullptr;
  std::string gt_path_, est_path_, aligned_path_, recon_path_, gt_mesh_path_, unit_;
  std::vector<std::string> align_;  ///< eval recon --align GROUNDTRUTH ESTIMATE
  double max_diff_ = 0, ate_offset_ = 0, ate_scale_ = 1, delta_ = 1, rpe_offset_ = 0, rpe_scale_ = 1,
         threshold_ = 0;
  std::size_t samples_ = 0;
  bool estimate_scale_ = false;
  CLI::Option *max_diff_opt_ = nullptr, *ate_offset_opt_ = nullptr, *ate_scale_opt_ = nullptr,
              *delta_opt_ = nullptr, *unit_opt_ = nullptr, *rpe_offset_opt_ = nullptr,
              *rpe_scale_opt_ = nullptr, *samples_opt_ = nullptr, *threshold_opt_ = nullptr;
  Outputs ate_out_, rpe_out_, recon_out_;
};

}  // namespace

std::unique_ptr<Command> make_eval_command(CLI::App& app) {
  return std::make_unique<EvalCommand>(app);
}

}  // namespace fdslam::app
