#include <iostream>
#include <optional>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include "fdslam/app/command.hpp"

#include <thread>

#include "fdslam/core/error.hpp"
#include "fdslam/place/descriptor_model.hpp"

namespace fdslam::app {

void DatasetFlags::add_to(CLI::App& sub) {
  layout_opt =
      sub.add_option("--layout", layout, "Data-set layout: auto, tum, icl, 7scenes, scannet (default auto)");
  intrinsics_opt = sub.add_option("--intrinsics", intrinsics, "Override intrinsics as fx,fy,cx,cy (pixels)");
  preset_opt =
      sub.add_option("--camera-preset", preset,
                     "Camera calibration: auto (the camera file, else the TUM camera the folder name "
                     "names, else the layout's default), none (no preset), tum-fr1, tum-fr2, tum-fr3 "
                     "(default auto)");
  distortion_opt = sub.add_option("--distortion", distortion,
                                  "Override the lens distortion removed on load as k1,k2,p1,p2,k3 (OpenCV's "
                                  "order; 0,0,0,0,0 for none)");
  depth_scale_opt =
      sub.add_option("--depth-scale", depth_scale, "Override raw depth units per metre (e.g. 5000)")
          ->check(positive_number());
}

void DatasetFlags::apply(io::DatasetConfig& config) const {
  if (layout_opt && layout_opt->count()) config.layout = io::parse_layout(layout);
  if (intrinsics_opt && intrinsics_opt->count()) config.intrinsics = parse_intrinsics(intrinsics);
  if (preset_opt && preset_opt->count()) config.camera_preset = io::parse_camera_preset(preset);
  if (distortion_opt && distortion_opt->count()) config.distortion = parse_distortion(distortion);
  if (depth_scale_opt && depth_scale_opt->count()) config.depth_scale = depth_scale;
}

namespace {

/// The first word of argv that is not a global option or its value: the command the user named, if any.
std::optional<std::string> named_command(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-c" || a == "--config" || a == "-j" || a == "--threads") {
      ++i;  // its value
      continue;
    }
    if (!a.empty() && a[0] == '-') continue;
    return a;
  }
  return std::nullopt;
}

/// "unknown command 'X'; the commands are: ..." when argv names no command of `app`.
std::optional<std::string> unknown_command(const CLI::App& app, int argc, const char* const* argv) {
  const auto word = named_command(argc, argv);
  if (!word) return std::nullopt;
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->get_name() == *word) return std::nullopt;
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  return "unknown command '" + *word + "'; the commands are: " + names + " ('fdslam --help' says more)";
}

/// While alive, log lines go to `err` (stderr in the binary), so that `out` holds only results; the
/// previous logger is back afterwards (`err` may not outlive the call).
class LogToStream {
 public:
  explicit LogToStream(std::ostream& err) : previous_(spdlog::default_logger()) {
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(err, /*force_flush=*/true);
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("fdslam", std::move(sink)));
  }
  ~LogToStream() { spdlog::set_default_logger(previous_); }
  LogToStream(const LogToStream&) = delete;
  LogToStream& operator=(const LogToStream&) = delete;

 private:
  std::shared_ptr<spdlog::logger> previous_;
};

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{
      "fdslam: RGB-D SLAM with dense sub-maps and a sparse feature back-end.\n"
      "Run 'fdslam COMMAND --help' for a command's options. The global options -c, -j and -v may also "
      "follow the command.",
      "fdslam"};
  app.require_subcommand(1);
  app.fallthrough();  // inherited by the commands: a global option after the command reaches the app
  app.set_version_flag("--version", "fdslam " FDSLAM_VERSION);
  std::string config_path;
  bool verbose = false;
  app.add_option("-c,--config", config_path, "YAML configuration file (see 'fdslam config --print')")
      ->check(CLI::ExistingFile);
  app.add_flag("-v,--verbose", verbose, "More log output");
  std::size_t threads = 0;
  app.add_option("-j,--threads", threads, "Worker threads for parallel loops (default: all cores)")
      ->check(positive_number());

  std::vector<std::unique_ptr<Command>> commands;
  commands.push_back(make_info_command(app));
  commands.push_back(make_synth_command(app));
  commands.push_back(make_eval_command(app));
  commands.push_back(make_run_command(app));
  commands.push_back(make_bench_command(app));
  commands.push_back(make_dataset_command(app));
  commands.push_back(make_train_command(app));
  commands.push_back(make_mesh_command(app));
  commands.push_back(make_fuse_command(app));
  commands.push_back(make_report_command(app));
  commands.push_back(make_config_command(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0)
      if (const auto message = unknown_command(app, argc, argv)) {
        err << "fdslam: error: " << *message << "\n";
        return 2;
      }
    std::ostringstream usage_out, usage_err;
    const int code = app.exit(e, usage_out, usage_err);
    out << usage_out.str();
    err << usage_err.str();
    return code == 0 ? 0 : 2;
  }
  const LogToStream logs(err);
  spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::info);
  std::optional<tbb::global_control> thread_limit;
  if (threads > 0) thread_limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  // libtorch starts with one thread here and runs 7-9x slower (docs/records/place/README.md).
  place::set_inference_threads(threads > 0 ? int(threads)
                                           : int(std::max(1u, std::thread::hardware_concurrency())));

  try {
    AppConfig config = config_path.empty() ? AppConfig{} : load_config(config_path);
    for (auto& command : commands) {
      if (!app.got_subcommand(command->subcommand())) continue;
      command->apply_flags(config);
      return command->run(config, out);
    }
    err << "fdslam: error: no command given\n";
    return 2;
  } catch (const InputError& e) {
    err << "fdslam: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "fdslam: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace fdslam::app
