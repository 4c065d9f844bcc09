// fdslam bench reloc DATASET: the frame-pair relocalisation benchmark (FD-SLAM's protocol) for the keypoint
// methods, as a table and JSON.
#include <iomanip>
#include <memory>
#include <ostream>

#include <nlohmann/json.hpp>

#include "fdslam/app/command.hpp"
#include "fdslam/app/progress.hpp"
#include "fdslam/core/error.hpp"
#include "fdslam/fpfh/fpfh.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/place/learned_method.hpp"
#include "fdslam/place_eval/fragment_dataset.hpp"
#include "fdslam/place_eval/reloc_benchmark.hpp"
#include "fdslam/place_eval/retrieval_benchmark.hpp"
#include "fdslam/registration/orb_method.hpp"
#include "fdslam/session/eval_json.hpp"

namespace fdslam::app {

using session::format_stats;
using session::to_json;
namespace {

/// The methods by name; "combined" pools the learned and ORB correspondences in one RANSAC. The model is
/// loaded only when a method needs it.
class MethodSet {
 public:
  MethodSet(const AppConfig& c, std::string model_path)
      : config_(c),
        model_path_(std::move(model_path)),
        orb_(std::make_unique<registration::OrbMethod>(c.place.orb)),
        fpfh_(std::make_unique<registration::FpfhMethod>(c.place.fpfh)) {}

  eval::RelocMethod get(const std::string& name) {
    if (name == "orb") return {name, {orb_.get()}};
    if (name == "fpfh") return {name, {fpfh_.get()}};
    if (name == "learned") return {name, {learned()}};
    if (name == "combined") return {name, {learned(), orb_.get()}};
    throw InputError("--methods: unknown method '" + name + "' (known: orb, fpfh, learned, combined)");
  }

 private:
  const registration::KeypointMethod* learned() {
    if (!learned_) {
      model_ = std::make_unique<place::DescriptorModel>(place::DescriptorModel::load(model_path_));
      learned_ = std::make_unique<place::LearnedMethod>(
          *model_, config_.pipeline.tsdf, config_.fragments.cloud, config_.place.match.against_every_point);
    }
    return learned_.get();
  }

  const AppConfig& config_;
  std::string model_path_;
  std::unique_ptr<registration::OrbMethod> orb_;
  std::unique_ptr<registration::FpfhMethod> fpfh_;
  std::unique_ptr<place::DescriptorModel> model_;
  std::unique_ptr<place::LearnedMethod> learned_;
};

class BenchCommand : public Command {
 public:
  explicit BenchCommand(CLI::App& app) {
    bench_ = app.add_subcommand("bench", "Benchmarks of the place-recognition layer")->require_subcommand(1);
    reloc_ = bench_->add_subcommand(
        "reloc",
        "Frame-pair relocalisation (FD-SLAM's protocol): frames selected every 0.2 rad or 0.2 m, pairs that "
        "share view (co-visibility alpha 0.4), relative pose by RANSAC on each method's matches; success "
        "below 0.2 rad and 0.2 m");
    reloc_->add_option("DATASET", dataset_, "Data-set folder with ground truth")->required();
    reloc_->add_option("--methods", methods_,
                       "Comma-separated: orb, fpfh, learned, combined (learned + orb; default orb,fpfh)");
    reloc_->add_option("--model", model_,
                       "Descriptor model for learned and combined (default: the shipped " +
                           place::default_model_path() + ")");
    pairs_opt_ = reloc_->add_option("--pairs", pairs_, "Pairs drawn (default 500)")->check(positive_number());
    seed_opt_ = reloc_->add_option("--seed", seed_, "Seed of the pair draw and of RANSAC (default 1)");
    reloc_->add_option("--json", json_file_, "Write the results as JSON to this file");
    flags_.add_to(*reloc_);

    retrieval_ = bench_->add_subcommand(
        "retrieval",
        "Place retrieval by the global descriptor on `fdslam dataset` folders: each fragment queries all "
        "others (not its neighbours in its sequence); recall@1 and @5 of a fragment it shares view with "
        "(alpha 0.4), and the time of one query against 1,000 stored descriptors");
    retrieval_->add_option("DATA", retrieval_data_, "Fragment data-set folders (index.json, clouds/)")
        ->required();
    retrieval_->add_option("--model", model_, "Descriptor model (default: the shipped one)");
    retrieval_->add_option("--skip", skip_adjacent_,
                           "Fragments this close in a query's sequence are not candidates (default 1)");
    retrieval_->add_option("--json", json_file_, "Write the results as JSON to this file");
  }
  CLI::App* subcommand() const override { return bench_; }

  void apply_flags(AppConfig& c) const override {
    flags_.apply(c.dataset);
    if (pairs_opt_->count()) c.reloc.max_pairs = pairs_;
    if (seed_opt_->count()) {
      c.reloc.seed = seed_;
      c.place.ransac.seed = seed_;
    }
  }

  int run(const AppConfig& config, std::ostream& out) override {
    return retrieval_->parsed() ? run_retrieval(out) : run_reloc(config, out);
  }

 private:
  int run_retrieval(std::ostream& out) const {
    const place::TrainingSet data = eval::load_training_set(retrieval_data_);
    const place::DescriptorModel model =
        place::DescriptorModel::load(model_.empty() ? place::default_model_path() : model_);
    ProgressBar bar("describe", data.clouds.size());
    eval::RetrievalConfig rc;
    rc.skip_adjacent = skip_adjacent_;
    const eval::RetrievalResult r = eval::run_retrieval_benchmark(
        data, model, rc, [&](std::size_t done, std::size_t) { bar.update(done); });
    bar.finish();
    out << std::fixed << std::setprecision(1) << r.fragments << " fragments, " << r.queries
        << " queries with a co-visible candidate: recall@1 " << 100.0 * r.recall_at_1 << " %, recall@5 "
        << 100.0 * r.recall_at_5 << " %; describe " << r.describe_ms << " ms per fragment; one query against "
        << eval::RetrievalConfig{}.timing_size << " descriptors " << std::setprecision(3) << r.query_ms
        << " ms\n";
    if (!json_file_.empty())
      io::write_text_file(json_file_, nlohmann::json{{"data", retrieval_data_},
                                                     {"fragments", r.fragments},
                                                     {"skip_adjacent", skip_adjacent_},
                                                     {"queries", r.queries},
                                                     {"recall_at_1", r.recall_at_1},
                                                     {"recall_at_5", r.recall_at_5},
                                                     {"describe_ms", r.describe_ms},
                                                     {"query_ms_1000", r.query_ms}}
                                              .dump(2) +
                                          "\n");
    return 0;
  }

  int run_reloc(const AppConfig& config, std::ostream& out) {
    const auto dataset = io::open_dataset(dataset_, config.dataset);
    MethodSet set(config, model_.empty() ? place::default_model_path() : model_);
    std::vector<eval::RelocMethod> methods;
    for (const std::string_view name : io::split_fields(methods_))
      methods.push_back(set.get(std::string(name)));
    if (methods.empty()) throw InputError("--methods: no method given");
    std::unique_ptr<ProgressBar> bar;
    std::string stage;
    const auto progress = [&](const std::string& s, std::size_t done, std::size_t total) {
      if (s != stage) {
        if (bar) bar->finish();
        stage = s;
        bar = std::make_unique<ProgressBar>(s == "pairs" ? "co-visible pairs" : s, total);
      }
      bar->update(done);
    };
    const eval::RelocBenchmarkResult r =
        eval::run_reloc_benchmark(*dataset, methods, config.place, config.reloc, progress);
    if (bar) bar->finish();
    print(r, methods, out);
    if (!json_file_.empty()) io::write_text_file(json_file_, results_json(r, methods).dump(2) + "\n");
    return 0;
  }

  nlohmann::json results_json(const eval::RelocBenchmarkResult& r,
                              const std::vector<eval::RelocMethod>& methods) const {
    nlohmann::json j{{"dataset", dataset_},
                     {"frames_with_pose", r.frames_with_pose},
                     {"selected_frames", r.selected.size()},
                     {"pairs", r.pairs.size()}};
    for (const auto& m : methods) j["methods"][m.name] = to_json(r.summaries.at(m.name));
    return j;
  }

  static void print(const eval::RelocBenchmarkResult& r, const std::vector<eval::RelocMethod>& methods,
                    std::ostream& out) {
    out << "frames with ground truth: " << r.frames_with_pose << ", selected: " << r.selected.size()
        << ", co-visible pairs scored: " << r.pairs.size() << "\n";
    out << std::left << std::setw(10) << "method" << std::right << std::setw(8) << "SR %" << std::setw(12)
        << "trans RMSE" << std::setw(12) << "rot RMSE" << std::setw(12) << "ms/pair" << std::setw(10)
        << "inliers"
        << "\n";
    for (const auto& m : methods) {
      const eval::MethodSummary& s = r.summaries.at(m.name);
      out << std::left << std::setw(10) << m.name << std::right << std::fixed << std::setprecision(1)
          << std::setw(8) << 100.0 * s.success_rate << std::setprecision(3) << std::setw(10) << s.trans_rmse
          << " m" << std::setprecision(2) << std::setw(8) << s.rot_rmse_deg << " deg" << std::setprecision(1)
          << std::setw(12) << s.ms_per_pair << std::setw(10) << std::setprecision(0) << s.median_inliers
          << "\n";
    }
  }

  CLI::App* bench_ = nullptr;
  CLI::App* reloc_ = nullptr;
  CLI::App* retrieval_ = nullptr;
  std::vector<std::string> retrieval_data_;
  std::size_t skip_adjacent_ = 1;
  std::string dataset_;
  std::string methods_ = "orb,fpfh";
  std::size_t pairs_ = 500;
  std::uint64_t seed_ = 1;
  std::string json_file_, model_;
  CLI::Option *pairs_opt_ = nullptr, *seed_opt_ = nullptr;
  DatasetFlags flags_;
};

}  // namespace

std::unique_ptr<Command> make_bench_command(CLI::App& app) {
  return std::make_unique<BenchCommand>(app);
}

}  // namespace fdslam::app
