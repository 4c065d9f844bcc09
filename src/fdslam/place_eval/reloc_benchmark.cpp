#include "fdslam/place_eval/reloc_benchmark.hpp"

#include <set>

#include "fdslam/core/error.hpp"
#include "fdslam/core/timer.hpp"

namespace fdslam::eval {

namespace {

struct Described {
  registration::Keypoints3d keypoints;
  double ms = 0.0;
};

void report(const ProgressFn& progress, const char* stage, std::size_t done, std::size_t total) {
  if (progress) progress(stage, done, total);
}

}  // namespace

RelocBenchmarkResult run_reloc_benchmark(const io::Dataset& dataset, const std::vector<RelocMethod>& methods,
                                         const eval::PlaceConfig& place, const RelocProtocol& protocol,
                                         const ProgressFn& progress) {
  protocol.validate("relocalisation protocol");
  RelocBenchmarkResult result;
  std::vector<std::size_t> with_pose;
  std::vector<Pose> poses;
  for (std::size_t i = 0; i < dataset.size(); ++i)
    if (const auto T = dataset.ground_truth(i)) {
      with_pose.push_back(i);
      poses.push_back(*T);
    }
  result.frames_with_pose = with_pose.size();
  if (with_pose.size() < 2)
    throw InputError(dataset.root() + ": the relocalisation benchmark needs ground-truth poses, and " +
                     std::to_string(with_pose.size()) + " frame(s) have one");
  const std::vector<std::size_t> selected = select_frames(poses, protocol);  // positions in with_pose
  for (std::size_t s : selected) result.selected.push_back(with_pose[s]);
  std::size_t loaded = 0;
  const auto depth_of = [&](std::size_t s) {
    report(progress, "pairs", ++loaded, selected.size());
    return dataset.frame(with_pose[s]).depth;
  };
  std::vector<FramePair> pairs = draw_covisible_pairs(selected, poses, depth_of, dataset.camera(), protocol);

  // Describe each paired frame once per keypoint kind.
  std::set<std::size_t> frames;
  for (const FramePair& p : pairs) frames.insert({p.a, p.b});
  std::set<const registration::KeypointMethod*> kinds;
  for (const RelocMethod& m : methods) kinds.insert(m.parts.begin(), m.parts.end());
  std::map<std::pair<std::size_t, const registration::KeypointMethod*>, Described> described;
  std::size_t done = 0;
  for (std::size_t s : frames) {
    const RgbdFrame f = dataset.frame(with_pose[s]);
    const registration::RgbdView view{f.colour, f.depth, dataset.camera()};
    for (const registration::KeypointMethod* k : kinds) {
      Stopwatch clock;
      Described d;
      d.keypoints = k->describe(view);
      d.ms = clock.elapsed_ms();
      described[{s, k}] = std::move(d);
    }
    report(progress, "describe", ++done, frames.size());
  }

  done = 0;
  for (const RelocMethod& m : methods) {
    std::vector<PairOutcome> outcomes;
    for (const FramePair& p : pairs) {
      double ms = 0.0;
      std::vector<registration::KeypointPair> kp;
      for (const registration::KeypointMethod* k : m.parts) {
        const Described& da = described.at({p.a, k});
        const Described& db = described.at({p.b, k});
        kp.push_back({&da.keypoints, &db.keypoints});
        ms += da.ms + db.ms;
      }
      Stopwatch clock;
      const registration::Registration r = registration::register_keypoints(kp, place.match, place.ransac);
      ms += clock.elapsed_ms();
      PairOutcome o = score_pair(r.estimate.T_a_b, poses[p.a].inverse() * poses[p.b], r.estimate.found);
      o.ms = ms;
      o.correspondences = r.correspondences;
      o.inliers = r.estimate.inliers.size();
      outcomes.push_back(o);
      report(progress, "register", ++done, methods.size() * pairs.size());
    }
    result.summaries[m.name] = summarise(outcomes, protocol);
  }
  for (FramePair& p : pairs) {
    p.a = with_pose[p.a];
    p.b = with_pose[p.b];
  }
  result.pairs = std::move(pairs);
  return result;
}

}  // namespace fdslam::eval
