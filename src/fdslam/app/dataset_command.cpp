// fdslam dataset OUT_DIR SEQUENCE...: the place-recognition fragments (clouds with ground-truth poses and
// their co-visibility) of sequences with ground truth.
#include <filesystem>
#include <memory>
#include <ostream>
#include <set>

#include "fdslam/app/command.hpp"
#include "fdslam/app/progress.hpp"
#include "fdslam/core/error.hpp"
#include "fdslam/place_eval/fragment_dataset.hpp"

namespace fdslam::app {
namespace {

class DatasetCommand : public Command {
 public:
  explicit DatasetCommand(CLI::App& app) {
    sub_ = app.add_subcommand(
        "dataset",
        "Place-recognition training data: every --fragment frames of each sequence fused into a cloud with "
        "its "
        "ground-truth pose, and the co-visibility of every two fragments of a sequence (index.json)");
    sub_->add_option("OUT_DIR", out_dir_, "Output folder (index.json, clouds/*.ply)")->required();
    sub_->add_option("SEQUENCES", sequences_,
                     "Data-set folders with ground truth; the folder name names each")
        ->required();
    fragment_opt_ = sub_->add_option("--fragment", fragment_, "Frames fused per fragment (default 50)")
                        ->check(positive_number());
    points_opt_ = sub_->add_option("--points", points_, "Point budget of each cloud (default 4096)")
                      ->check(positive_number());
    flags_.add_to(*sub_);
  }
  CLI::App* subcommand() const override { return sub_; }

  void apply_flags(AppConfig& c) const override {
    flags_.apply(c.dataset);
    if (fragment_opt_->count()) c.fragments.frames_per_fragment = fragment_;
    if (points_opt_->count()) c.fragments.cloud.max_points = points_;
  }

  int run(const AppConfig& config, std::ostream& out) override {
    const eval::FragmentSettings settings{config.fragments, config.pipeline.tsdf, config.reloc.covisibility};
    std::set<std::string> names;
    std::vector<std::pair<std::string, std::unique_ptr<io::Dataset>>> opened;
    for (const std::string& folder : sequences_) {  // open all first: layout errors show before any work
      std::filesystem::path path = std::filesystem::path(folder).lexically_normal();
      if (path.filename().empty()) path = path.parent_path();  // "seq/" names "seq"
      const std::string name = path.filename().string();
      if (!names.insert(name).second)
        throw InputError(folder + ": another sequence is also named '" + name + "' (rename one folder)");
      opened.emplace_back(name, io::open_dataset(folder, config.dataset));
    }
    eval::FragmentDataset data;
    for (const auto& [name, dataset] : opened) {
      std::unique_ptr<ProgressBar> bar;
      eval::add_fragments(*dataset, name, out_dir_, settings, data,
                          [&](const std::string&, std::size_t done, std::size_t total) {
                            if (!bar) bar = std::make_unique<ProgressBar>(name, total);
                            bar->update(done);
                          });
      if (bar) bar->finish();
    }
    eval::write_index(out_dir_, settings, data);
    std::size_t shared = 0;
    for (const auto& o : data.overlaps) shared += o.a_in_b >= settings.covisibility.alpha;
    out << "wrote " << data.fragments.size() << " fragments of " << opened.size() << " sequence(s) to "
        << out_dir_ << " (" << data.overlaps.size() << " same-sequence pairs, " << shared
        << " sharing view at alpha " << settings.covisibility.alpha << ")\n";
    for (const std::string& s : data.skipped) out << "  skipped " << s << "\n";
    return data.fragments.empty() ? 1 : 0;
  }

 private:
  CLI::App* sub_ = nullptr;
  std::string out_dir_;
  std::vector<std::string> sequences_;
  std::size_t fragment_ = 50, points_ = 4096;
  CLI::Option *fragment_opt_ = nullptr, *points_opt_ = nullptr;
  DatasetFlags flags_;
};

}  // namespace

std::unique_ptr<Command> make_dataset_command(CLI::App& app) {
  return std::make_unique<DatasetCommand>(app);
}

}  // namespace fdslam::app
