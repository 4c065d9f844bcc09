// fdslam synth OUT_DIR: render the built-in synthetic sequence (TUM layout + ground-truth mesh).
#include <ostream>

#include "fdslam/app/command.hpp"
#include "fdslam/app/progress.hpp"
#include "fdslam/core/error.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/io/camera_presets.hpp"
#include "fdslam/sim/random_scene.hpp"
#include "fdslam/sim/sequence.hpp"

namespace fdslam::app {
namespace {

class SynthCommand : public Command {
 public:
  explicit SynthCommand(CLI::App& app) {
    sub_ = app.add_subcommand("synth", "Render the synthetic indoor loop sequence with exact ground truth");
    sub_->add_option("OUT_DIR", out_dir_, "Output folder (TUM RGB-D layout, plus scene_mesh.ply)")
        ->required();
    frames_opt_ = sub_->add_option("--frames", frames_, "Number of frames over the closed loop (default 600)")
                      ->check(positive_number());
    first_opt_ =
        sub_->add_option("--first", first_, "Write only the first N frames of the loop (default all)")
            ->check(positive_number());
    blackout_opt_ = sub_->add_option("--blackout", blackout_,
                                     "Frames BEGIN:END (half-open) written black with no depth while the "
                                     "camera moves on: a kidnapped camera");
    noise_opt_ = sub_->add_option("--noise", noise_, "Sensor noise model: on or off (default on)")
                     ->check(CLI::IsMember({"on", "off"}));
    seed_opt_ = sub_->add_option("--seed", seed_, "Texture and noise seed (default 1)");
    width_opt_ =
        sub_->add_option("--width", width_, "Image width in pixels (default 640)")->check(positive_number());
    height_opt_ = sub_->add_option("--height", height_, "Image height in pixels (default 480)")
                      ->check(positive_number());
    scene_opt_ =
        sub_->add_option(
                "--scene", scene_,
                "default (the fixed room), random (a room drawn from --seed) or building (rooms along "
                "a corridor, visited twice: give --frames so the camera moves at most 3 cm a frame; the "
                "error names the number; default default)")
            ->check(CLI::IsMember({"default", "random", "building"}));
    texturing_opt_ =
        sub_->add_option("--texturing", texturing_,
                         "Paint of a random room: textured, textureless or mixed (default mixed)")
            ->check(CLI::IsMember({"textured", "textureless", "mixed"}));
    identical_opt_ = sub_->add_flag("--identical-rooms", identical_,
                                    "With --scene building: every room furnished and painted alike (places that "
                                    "look the same but are other rooms)");
    effects_opt_ =
        sub_->add_option("--camera-effects", effects_,
                         "Exposure and white-balance drift and vignetting of the colour images: on "
                         "(exposure log-gain 0.3, white balance 0.05, vignetting 0.3) or off "
                         "(default off; synth.camera_effects sets each)")
            ->check(CLI::IsMember({"on", "off"}));
    distortion_opt_ = sub_->add_option("--distortion", distortion_,
                                       "Lens distortion of the images as k1,k2,p1,p2,k3 (OpenCV's order), or "
                                       "tum-fr1 / tum-fr2 for those cameras' (default none)");
  }
  CLI::App* subcommand() const override { return sub_; }

  void apply_flags(AppConfig& c) const override {
    if (frames_opt_->count()) c.synth.frames = frames_;
    if (first_opt_->count()) c.synth.first_frames = first_;
    if (noise_opt_->count()) c.synth.noise = noise_ == "on";
    if (blackout_opt_->count()) {
      const std::size_t colon = blackout_.find(':');
      try {
        if (colon == std::string::npos) throw std::invalid_argument("no colon");
        std::size_t end = 0;
        c.synth.blackout_begin = std::stoul(blackout_.substr(0, colon), &end);
        if (end != colon || blackout_[0] == '-') throw std::invalid_argument("begin");
        c.synth.blackout_end = std::stoul(blackout_.substr(colon + 1), &end);
        if (end != blackout_.size() - colon - 1 || blackout_[colon + 1] == '-')
          throw std::invalid_argument("end");
      } catch (const std::exception&) {
        throw InputError("--blackout '" + blackout_ + "': expected BEGIN:END (frame indices)");
      }
      if (c.synth.blackout_end <= c.synth.blackout_begin)
        throw InputError("--blackout '" + blackout_ + "': END must be greater than BEGIN");
    }
    if (seed_opt_->count()) c.synth.seed = seed_;
    if (width_opt_->count()) c.synth.width = width_;
    if (height_opt_->count()) c.synth.height = height_;
    if (scene_opt_->count()) c.synth.scene = sim::parse_scene_kind(scene_);
    if (identical_opt_->count()) c.synth.building.identical_rooms = true;
    if (texturing_opt_->count()) c.synth.random.texturing = sim::parse_texturing(texturing_);
    if (effects_opt_->count())
      c.synth.camera_effects = effects_ == "on" ? sim::CameraEffects::typical() : sim::CameraEffects{};
    if (distortion_opt_->count())
      c.synth.distortion = distortion_.rfind("tum-", 0) == 0
                               ? io::tum_camera(io::parse_camera_preset(distortion_)).distortion
                               : parse_distortion(distortion_);
  }

  int run(const AppConfig& config, std::ostream& out) override {
    config.synth.validate();
    const std::size_t frames = config.synth.written_frames();
    ProgressBar bar("rendering", frames);
    const Stopwatch clock;
    sim::write_sequence(out_dir_, config.synth, [&](std::size_t done, std::size_t total) {
      const double fps = static_cast<double>(done) / std::max(1e-9, clock.elapsed_ms() / 1000.0);
      bar.update(done, std::to_string(static_cast<int>(fps)) + " fps");
      (void)total;
    });
    const double seconds = clock.elapsed_ms() / 1000.0;
    bar.finish();
    if (config.synth.blackout_end > config.synth.blackout_begin)
      out << "frames " << config.synth.blackout_begin << " to " << config.synth.blackout_end - 1
          << " are blacked out (no colour, no depth; ground truth kept)\n";
    const auto camera = config.synth.camera();
    out << "wrote " << frames << " frames (" << camera.width << "x" << camera.height << ", noise "
        << (config.synth.noise ? "on" : "off") << ", " << sim::to_string(config.synth.scene) << " scene"
        << (config.synth.scene == sim::SceneKind::Random
                ? " (" + sim::to_string(config.synth.random.texturing) + ")"
                : "")
        << ", seed " << config.synth.seed << ") to " << out_dir_ << " in " << seconds << " s ("
        << static_cast<double>(frames) / seconds << " frames/s)\n"
        << "  ground truth: " << out_dir_ << "/groundtruth.txt, surface: " << out_dir_ << "/scene_mesh.ply\n";
    return 0;
  }

 private:
  CLI::App* sub_ = nullptr;
  bool identical_ = false;
  std::string out_dir_, noise_, scene_, texturing_, blackout_, distortion_, effects_;
  std::size_t frames_ = 0, first_ = 0;
  std::uint64_t seed_ = 1;
  int width_ = 0, height_ = 0;
  CLI::Option *frames_opt_ = nullptr, *blackout_opt_ = nullptr, *first_opt_ = nullptr, *noise_opt_ = nullptr,
              *seed_opt_ = nullptr, *width_opt_ = nullptr, *height_opt_ = nullptr, *scene_opt_ = nullptr,
              *texturing_opt_ = nullptr, *identical_opt_ = nullptr, *distortion_opt_ = nullptr, *effects_opt_ = nullptr;
};

}  // namespace

std::unique_ptr<Command> make_synth_command(CLI::App& app) {
  return std::make_unique<SynthCommand>(app);
}

}  // namespace fdslam::app
