// fdslam mesh MAP_DIR: fuses a saved map's anchored sub-maps at their poses into one TSDF and writes its
// mesh (issue 19).
#include <ostream>

#include <spdlog/spdlog.h>

#include "fdslam/app/command.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/pipeline/map_archive.hpp"
#include "fdslam/session/run_outputs.hpp"

namespace fdslam::app {
namespace {

class MeshCommand : public Command {
 public:
  explicit MeshCommand(CLI::App& app) {
    sub_ = app.add_subcommand("mesh", "Fuse a map saved by 'run --save-map' and write its mesh (PLY)");
    sub_->add_option("MAP_DIR", folder_, "Folder of a saved map (manifest.json, submap_*.tsdf)")->required();
    sub_->add_option("--out", out_, "Mesh file to write (default out/mesh.ply)");
    sub_->add_flag("--include-unanchored", include_unanchored_,
                   "Also fuse sub-maps never relocalised into the map (their poses are guesses)");
    sub_->footer(
        "The global TSDF uses pipeline.tsdf from -c (voxel size, truncation); each sub-map is freed once "
        "fused.\nExample: fdslam run data/redkitchen --save-map out/kitchen_map && fdslam mesh "
        "out/kitchen_map --out kitchen.ply");
  }
  CLI::App* subcommand() const override { return sub_; }
  void apply_flags(AppConfig&) const override {}

  int run(const AppConfig& config, std::ostream& out) override {
    session::check_mesh_output(out_);
    Stopwatch clock;
    pipeline::MapArchive map = pipeline::load_map(folder_, config.pipeline.tsdf);
    const double load_s = clock.elapsed_ms() / 1000.0;
    clock.reset();
    std::size_t fused = 0;
    for (const pipeline::Submap& s : map.submaps) fused += s.anchored || include_unanchored_ ? 1 : 0;
    const map::TsdfVolume global =
        pipeline::fuse_and_release(map.submaps, config.pipeline.tsdf, include_unanchored_);
    const TriangleMesh mesh = global.extract_mesh();
    session::write_mesh_output(out_, mesh);
    out << "loaded " << map.submaps.size() << " sub-maps from " << folder_ << " in " << load_s << " s; fused "
        << fused << (fused < map.submaps.size() ? " (the others are unanchored)" : "") << " and meshed in "
        << clock.elapsed_ms() / 1000.0 << " s\n"
        << "mesh: " << mesh.vertices.size() << " vertices, " << mesh.triangles.size() << " triangles -> "
        << out_ << "\n";
    if (mesh.triangles.empty()) spdlog::warn("the mesh is empty: no anchored sub-map holds a surface");
    return 0;
  }

 private:
  CLI::App* sub_ = nullptr;
  std::string folder_, out_ = "out/mesh.ply";
  bool include_unanchored_ = false;
};

}  // namespace

std::unique_ptr<Command> make_mesh_command(CLI::App& app) {
  return std::make_unique<MeshCommand>(app);
}

}  // namespace fdslam::app
