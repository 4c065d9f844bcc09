// fdslam report RUN_DIR: report.html of a run folder (issue 19).
#include <ostream>

#include "fdslam/app/command.hpp"
#include "fdslam/report/run_report.hpp"

namespace fdslam::app {
namespace {

class ReportCommand : public Command {
 public:
  explicit ReportCommand(CLI::App& app) {
    sub_ = app.add_subcommand("report", "Write report.html of a run folder: one page that opens from disk");
    sub_->add_option("RUN_DIR", folder_, "Output folder of 'fdslam run' (stats.json, timing.csv, ...)")
        ->required();
    sub_->add_option("--max-triangles", config_.max_mesh_triangles,
                     "The 3-D view's mesh is decimated to at most this many triangles (default 200000)")
        ->check(positive_number());
    sub_->footer(
        "The page: trajectory from above against the ground truth, translation error over time with lost and "
        "relocalised frames, time per frame by stage, sub-maps and loop candidates, the stats.json figures, "
        "and a 3-D view of mesh.ply and the trajectory (three.js, inside the page).\nExample: fdslam run "
        "data/redkitchen --out out/kitchen && fdslam report out/kitchen");
  }
  CLI::App* subcommand() const override { return sub_; }
  void apply_flags(AppConfig&) const override {}

  int run(const AppConfig&, std::ostream& out) override {
    const report::ReportSummary s = report::write_report(folder_, config_);
    out << "report: " << s.path << " (" << s.frames << " frames"
        << (s.ground_truth ? ", with ground truth" : ", no ground truth") << ", mesh "
        << (s.source_triangles ? std::to_string(s.mesh_triangles) + " of " +
                                     std::to_string(s.source_triangles) + " triangles"
                               : std::string("none"))
        << ", " << s.bytes / 1024 << " KB)\n";
    return 0;
  }

 private:
  CLI::App* sub_ = nullptr;
  std::string folder_;
  report::ReportConfig config_;
};

}  // namespace

std::unique_ptr<Command> make_report_command(CLI::App& app) {
  return std::make_unique<ReportCommand>(app);
}

}  // namespace fdslam::app
