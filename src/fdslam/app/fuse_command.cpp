// fdslam fuse DATASET: the data set's frames integrated at their ground-truth poses into one TSDF, meshed:
// the reference model for `eval recon` where a data set has no ground-truth mesh (7-Scenes, TUM).
#include <optional>
#include <ostream>

#include <spdlog/spdlog.h>

#include "fdslam/app/command.hpp"
#include "fdslam/app/progress.hpp"
#include "fdslam/core/error.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/io/frame_selection.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/session/run_outputs.hpp"

namespace fdslam::app {
namespace {

class FuseCommand : public Command {
 public:
  explicit FuseCommand(CLI::App& app) {
    sub_ =
        app.add_subcommand("fuse",
                           "Fuse a data set's frames at their ground-truth poses into one TSDF and write "
                           "its mesh (PLY): the reference model where the data set has no ground-truth mesh");
    sub_->add_option("DATASET", folder_, "Data-set folder with ground truth")->required();
    sub_->add_option("--out", out_, "Mesh file to write (default out/reference.ply)");
    sub_->add_option("--frames", selection_.ranges,
                     "Frame index ranges, half-open and in order, e.g. 0:500 (default all)");
    sub_->add_option("--stride", selection_.stride, "Keep every N-th frame of the selection (default 1)")
        ->check(positive_number());
    sub_->add_option("--origin", origin_,
                     "first: the first fused frame is the origin, as in 'fdslam run' outputs (its world is "
                     "its first frame); world: the ground truth's own frame (default first)")
        ->check(CLI::IsMember({"first", "world"}));
    flags_.add_to(*sub_);
    sub_->footer(
        "The TSDF uses pipeline.tsdf from -c (voxel size, truncation, depth range). Frames without a "
        "ground-truth pose are skipped and counted.\nExample: fdslam fuse data/redkitchen --out "
        "out/kitchen_reference.ply && fdslam eval recon out/run/mesh.ply out/kitchen_reference.ply");
  }
  CLI::App* subcommand() const override { return sub_; }
  void apply_flags(AppConfig& c) const override { flags_.apply(c.dataset); }

  int run(const AppConfig& config, std::ostream& out) override {
    session::check_mesh_output(out_);
    const auto dataset = io::open_dataset(folder_, config.dataset);
    const std::vector<std::size_t> frames = io::select_frames(selection_, dataset->size());
    const Stopwatch clock;
    map::TsdfVolume volume(config.pipeline.tsdf);
    std::optional<Pose> T_origin_world;  // --origin first: the first fused frame's T_world_camera inverse
    std::size_t fused = 0, without_pose = 0;
    ProgressBar bar("fusing", frames.size());
    for (std::size_t i = 0; i < frames.size(); ++i) {
      bar.update(i + 1);
      const std::optional<Pose> T_world_camera = dataset->ground_truth(frames[i]);
      if (!T_world_camera) {
        ++without_pose;
        continue;
      }
      if (!T_origin_world) T_origin_world = origin_ == "first" ? T_world_camera->inverse() : Pose::Identity();
      volume.integrate(dataset->frame(frames[i]), dataset->camera(), *T_origin_world * *T_world_camera);
      ++fused;
    }
    bar.finish();
    if (fused == 0) throw InputError(folder_ + ": none of the selected frames has a ground-truth pose");
    const TriangleMesh mesh = volume.extract_mesh();
    session::write_mesh_output(out_, mesh);
    out << "fused " << fused << " frames at their ground-truth poses"
        << (without_pose ? " (" + std::to_string(without_pose) + " without one skipped)" : std::string())
        << " in " << clock.elapsed_ms() / 1000.0 << " s\nmesh: " << mesh.vertices.size() << " vertices, "
        << mesh.triangles.size() << " triangles -> " << out_ << "\n";
    return 0;
  }

 private:
  CLI::App* sub_ = nullptr;
  std::string folder_, out_ = "out/reference.ply", origin_ = "first";
  io::FrameSelection selection_;
  DatasetFlags flags_;
};

}  // namespace

std::unique_ptr<Command> make_fuse_command(CLI::App& app) {
  return std::make_unique<FuseCommand>(app);
}

}  // namespace fdslam::app
