// fdslam info DATASET: what a data-set folder holds.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>

#include <nlohmann/json.hpp>

#include "fdslam/app/command.hpp"
#include "fdslam/app/progress.hpp"
#include "fdslam/eval/stats.hpp"
#include "fdslam/session/plausibility.hpp"

namespace fdslam::app {
namespace {

/// Above this fraction of the valid depth beyond the TSDF's range, info warns.
constexpr double kBeyondMapWarning = 0.25;

struct DepthSummary {
  std::size_t frames_scanned = 0;
  std::size_t frames_without_depth = 0;
  double min = 0.0, max = 0.0, median_of_medians = 0.0, valid_fraction = 0.0;
  double beyond_map_fraction = 0.0;  ///< of the valid depth: farther than the TSDF integrates
};

// Depth statistics over every `stride`-th frame; `map_max_depth` (m) is the TSDF's integration range.
DepthSummary summarise_depth(const io::Dataset& dataset, std::size_t stride, double map_max_depth) {
  DepthSummary s;
  std::vector<double> medians;
  double lo = INFINITY, hi = 0.0, valid = 0.0, pixels = 0.0, beyond = 0.0;
  ProgressBar bar("scanning depth", (dataset.size() + stride - 1) / stride);
  for (std::size_t i = 0; i < dataset.size(); i += stride) {
    const RgbdFrame f = dataset.frame(i);
    std::vector<double> values;
    values.reserve(f.depth.total());
    for (int v = 0; v < f.depth.rows; ++v)
      for (int u = 0; u < f.depth.cols; ++u)
        if (const float d = f.depth.at<float>(v, u); d > 0.0f) values.push_back(d);
    pixels += static_cast<double>(f.depth.total());
    valid += static_cast<double>(values.size());
    beyond += static_cast<double>(
        std::count_if(values.begin(), values.end(), [&](double d) { return d > map_max_depth; }));
    if (values.empty())
      ++s.frames_without_depth;
    else {
      const auto [a, b] = std::minmax_element(values.begin(), values.end());
      lo = std::min(lo, *a);
      hi = std::max(hi, *b);
      medians.push_back(eval::median(std::move(values)));
    }
    bar.update(++s.frames_scanned);
  }
  bar.finish();
  s.min = std::isfinite(lo) ? lo : 0.0;
  s.max = hi;
  s.median_of_medians = eval::median(medians);
  s.valid_fraction = pixels > 0 ? valid / pixels : 0.0;
  s.beyond_map_fraction = valid > 0 ? beyond / valid : 0.0;
  return s;
}

class InfoCommand : public Command {
 public:
  explicit InfoCommand(CLI::App& app) {
    sub_ = app.add_subcommand(
        "info", "Describe a data set: layout, frames, resolution, intrinsics, depth, ground truth");
    sub_->add_option("DATASET", folder_, "Data-set folder (TUM, ICL-NUIM, 7-Scenes or ScanNet layout)")
        ->required();
    flags_.add_to(*sub_);
    sub_->add_option("--stride", stride_,
                     "Scan the depth of every N-th frame (default: about 50 frames in all)")
        ->check(positive_number());
    sub_->add_flag("--json", json_, "Print as JSON");
  }
  CLI::App* subcommand() const override { return sub_; }
  void apply_flags(AppConfig& c) const override { flags_.apply(c.dataset); }

  int run(const AppConfig& config, std::ostream& out) override {
    const auto dataset = io::open_dataset(folder_, config.dataset);
    const std::size_t n = dataset->size();
    const std::size_t stride = stride_ > 0 ? stride_ : std::max<std::size_t>(1, n / 50);
    const RgbdFrame first = dataset->frame(0), last = dataset->frame(n - 1);
    std::size_t with_gt = 0;
    if (dataset->has_ground_truth())
      for (std::size_t i = 0; i < n; i += stride) with_gt += dataset->frame(i).T_world_camera ? 1 : 0;
    const double map_max_depth = config.pipeline.tsdf.max_depth;
    const DepthSummary depth = summarise_depth(*dataset, stride, map_max_depth);
    const PinholeCamera cam = dataset->camera();
    std::vector<std::string> warnings = dataset->warnings();
    for (std::string& w :
         session::plausibility_warnings({cam, dataset->depth_scale(), depth.median_of_medians}))
      warnings.push_back(std::move(w));
    nlohmann::json j = {{"folder", folder_},
                        {"layout", io::to_string(dataset->layout())},
                        {"frames", n},
                        {"duration_s", last.timestamp - first.timestamp},
                        {"width", cam.width},
                        {"height", cam.height},
                        {"intrinsics", {{"fx", cam.fx}, {"fy", cam.fy}, {"cx", cam.cx}, {"cy", cam.cy}}},
                        {"camera_source", dataset->camera_source()},
                        {"distortion", dataset->distortion().coefficients()},
                        {"depth_correction", dataset->depth_correction()},
                        {"depth_scale", dataset->depth_scale()},
                        {"ground_truth", dataset->has_ground_truth()},
                        {"colour_registered", dataset->colour_registered()},
                        {"depth",
                         {{"frames_scanned", depth.frames_scanned},
                          {"min_m", depth.min},
                          {"max_m", depth.max},
                          {"median_m", depth.median_of_medians},
                          {"valid_fraction", depth.valid_fraction},
                          {"beyond_map_fraction", depth.beyond_map_fraction},
                          {"map_max_depth_m", map_max_depth},
                          {"frames_without_depth", depth.frames_without_depth}}},
                        {"warnings", warnings}};
    if (json_) {
      out << j.dump(2) << "\n";
      return 0;
    }
    out << std::fixed << std::setprecision(3) << "folder        " << folder_ << "\n"
        << "layout        " << io::to_string(dataset->layout()) << "\n"
        << "frames        " << n << " (" << (last.timestamp - first.timestamp) << " s)\n"
        << "resolution    " << cam.width << "x" << cam.height << "\n"
        << "intrinsics    fx=" << cam.fx << " fy=" << cam.fy << " cx=" << cam.cx << " cy=" << cam.cy << "\n"
        << "camera        " << dataset->camera_source() << "\n"
        << "distortion    " << dataset->distortion().to_string()
        << (dataset->distortion().none() ? "" : " (removed on load)") << "\n"
        << "depth factor  " << std::setprecision(4) << dataset->depth_correction() << std::setprecision(3)
        << "\n"
        << "depth scale   " << dataset->depth_scale() << " units/m\n"
        << "colour        "
        << (dataset->colour_registered() ? "registered to depth" : "NOT registered to depth (approximate)")
        << "\n"
        << "depth range   " << depth.min << " .. " << depth.max << " m, median " << depth.median_of_medians
        << " m, " << std::setprecision(1) << 100.0 * depth.valid_fraction << "% valid ("
        << depth.frames_scanned << " frames scanned)\n"
        << "ground truth  "
        << (dataset->has_ground_truth()
                ? "yes (" + std::to_string(with_gt) + " of " + std::to_string(depth.frames_scanned) +
                      " scanned frames have a pose)"
                : std::string("no"))
        << "\n";
    for (const std::string& w : warnings) out << "warning       " << w << "\n";
    if (depth.frames_without_depth > 0)
      out << "warning       " << depth.frames_without_depth
          << " scanned frame(s) have no valid depth at all\n";
    // The threshold and the fractions measured on every sequence: docs/records/tracker.md, cross-validation.
    if (depth.beyond_map_fraction > kBeyondMapWarning)
      out << "warning       " << std::setprecision(0) << 100.0 * depth.beyond_map_fraction
          << "% of the valid depth lies beyond pipeline.tsdf.max_depth = " << std::setprecision(1)
          << map_max_depth << " m: the map holds none of it, and views of mostly far surfaces lose "
          << "tracking (docs/records/tracker.md); consider raising pipeline.tsdf.max_depth\n";
    return 0;
  }

 private:
  CLI::App* sub_ = nullptr;
  std::string folder_;
  DatasetFlags flags_;
  std::size_t stride_ = 0;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> make_info_command(CLI::App& app) {
  return std::make_unique<InfoCommand>(app);
}

}  // namespace fdslam::app
