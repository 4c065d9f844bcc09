#pragma once
// The CLI's subcommands. Each registers its options on a CLI11 subcommand and runs on the resolved
// configuration (defaults < config file < flags).
#include <iosfwd>
#include <memory>
#include <vector>

#include <CLI/CLI.hpp>

#include "fdslam/app/config.hpp"
#include "fdslam/app/validators.hpp"

namespace fdslam::app {

class Command {
 public:
  virtual ~Command() = default;
  /// The subcommand this command registered, for dispatch.
  virtual CLI::App* subcommand() const = 0;
  /// Applies this command's flags over `config` (only flags the user gave).
  virtual void apply_flags(AppConfig& config) const = 0;
  /// Runs; prints results to `out`. Throws InputError for bad input. Returns the process exit code.
  virtual int run(const AppConfig& config, std::ostream& out) = 0;
};

std::unique_ptr<Command> make_info_command(CLI::App& app);
std::unique_ptr<Command> make_synth_command(CLI::App& app);
std::unique_ptr<Command> make_eval_command(CLI::App& app);
std::unique_ptr<Command> make_config_command(CLI::App& app);
std::unique_ptr<Command> make_run_command(CLI::App& app);
std::unique_ptr<Command> make_bench_command(CLI::App& app);
std::unique_ptr<Command> make_dataset_command(CLI::App& app);
std::unique_ptr<Command> make_train_command(CLI::App& app);
std::unique_ptr<Command> make_mesh_command(CLI::App& app);
std::unique_ptr<Command> make_fuse_command(CLI::App& app);
std::unique_ptr<Command> make_report_command(CLI::App& app);

/// Adds --layout, --intrinsics and --depth-scale to `sub`; apply_dataset_flags copies the given ones.
struct DatasetFlags {
  std::string layout, intrinsics, preset, distortion;
  double depth_scale = 0.0;
  CLI::Option *layout_opt = nullptr, *intrinsics_opt = nullptr, *depth_scale_opt = nullptr,
              *preset_opt = nullptr, *distortion_opt = nullptr;
  void add_to(CLI::App& sub);
  void apply(io::DatasetConfig& config) const;
};

/// Parses argv and runs the chosen command. Errors are printed to `err` as "fdslam: error: ...".
/// Returns the exit code: 0 success, 1 failure of the work, 2 bad input or usage.
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace fdslam::app
