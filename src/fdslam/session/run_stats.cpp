#include "fdslam/session/run_stats.hpp"

#include <algorithm>
#include <cmath>

#include "fdslam/core/se3.hpp"
#include "fdslam/eval/stats.hpp"
#include "fdslam/session/eval_json.hpp"

namespace fdslam::session {
namespace {

std::vector<double> column(const std::vector<pipeline::FrameRecord>& frames,
                           double pipeline::FrameTiming::*field) {
  std::vector<double> v;
  v.reserve(frames.size());
  for (const auto& f : frames) v.push_back(f.timing.*field);
  return v;
}

/// One summary (eval::mean, eval::median) of each stage's milliseconds over the frames.
nlohmann::json per_stage(const std::vector<pipeline::FrameRecord>& frames,
                         double (*summary)(std::vector<double>)) {
  using T = pipeline::FrameTiming;
  nlohmann::json out;
  for (const auto& [name, field] : {std::pair{"pyramid", &T::pyramid}, std::pair{"tracking", &T::tracking},
                                    std::pair{"integration", &T::integration},
                                    std::pair{"raycast", &T::raycast}, std::pair{"total", &T::total}})
    out[name] = summary(column(frames, field));
  return out;
}

/// Where the sub-maps' volumes ended up (pipeline.map_memory: resident, compact in memory, on disk).
nlohmann::json map_memory_json(const pipeline::System& system) {
  const pipeline::MapMemoryConfig& c = system.config().map_memory;
  const pipeline::MapMemoryReport r = system.map_memory_report();
  return {{"compact", c.compact},         {"budget_mb", c.budget_mb},
          {"keep_recent", c.keep_recent}, {"resident_submaps", r.resident},
          {"compact_submaps", r.compact}, {"on_disk_submaps", r.on_disk},
          {"compactions", r.compactions}, {"spills", r.spills},
          {"spill_error", r.error},       {"short_of_budget", r.short_of_budget}};
}

/// How often the fast-camera check ran and which retry tracked the frame (frames.csv has them per frame).
nlohmann::json recovery_json(const std::vector<pipeline::FrameRecord>& frames) {
  std::size_t checked = 0, feature = 0, wide = 0;
  for (const pipeline::FrameRecord& f : frames)
    checked += f.feature_checked, feature += f.feature_guess, wide += f.wide_search;
  return {{"checked_frames", checked}, {"feature_retries", feature}, {"wide_searches", wide}};
}

/// Frames after which the model was ray-cast (once or, in a hand-over, twice).
std::size_t frames_with_raycasts(const std::vector<pipeline::FrameRecord>& frames) {
  std::size_t n = 0;
  for (const pipeline::FrameRecord& f : frames) n += f.model_raycasts > 0;
  return n;
}

nlohmann::json pose_json(const Pose& T) {
  const Quat q(T.linear());
  const Vec3 t = T.translation();
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

/// The second look's scores (pipeline/verification.hpp); -1: not measured, null: infinite (degenerate).
nlohmann::json scores_json(const pipeline::AlignmentScores& s) {
  return {{"overlap", s.overlap},
          {"agreement", s.agreement},
          {"free_space_violation", s.free_space_violation},
          {"volume_violation", s.volume_violation},
          {"sigma_translation", s.sigma_translation},
          {"sigma_rotation_deg", s.sigma_rotation_deg},
          {"directions", s.directions},
          {"failed", s.failed}};
}

/// One loop or relocalisation candidate, with the keyframes the ground-truth check compares.
nlohmann::json candidate_json(const pipeline::System& system, const pipeline::LoopCandidate& c) {
  nlohmann::json j = {{"submap", c.submap},
                      {"target_submap", c.candidate},
                      {"keyframe", system.submaps()[std::size_t(c.submap)].keyframe.frame_index},
                      {"target_keyframe", system.submaps()[std::size_t(c.candidate)].keyframe.frame_index},
                      {"rank", c.rank},
                      {"distance", c.distance},
                      {"matches", c.matches},
                      {"ransac_inliers", c.inliers},
                      {"tracked", c.tracked},
                      {"inlier_fraction", c.inlier_fraction},
                      {"reverse_inlier_fraction", c.reverse_inlier_fraction},
                      {"verify_ms", c.verify_ms},
                      {"accepted", c.accepted},
                      {"reason", c.reason}};
  if (c.scores.directions > 0) j["scores"] = scores_json(c.scores);
  if (c.inliers > 0 || (c.rank < 0 && c.tracked)) j["T_target_submap"] = pose_json(c.T_candidate_submap);
  return j;
}

/// Every loop candidate of the learned place recognition (stats.json `loops`).
nlohmann::json loops_json(const pipeline::System& system) {
  nlohmann::json candidates = nlohmann::json::array();
  int accepted = 0, learned = 0, learned_accepted = 0;
  std::vector<double> verify_ms;  // of the candidates verified densely (on the loop-closing thread)
  for (const auto& c : system.loop_candidates()) {
    if (c.verify_ms > 0.0) verify_ms.push_back(c.verify_ms);
    accepted += c.accepted ? 1 : 0;
    learned += c.rank >= 0 ? 1 : 0;
    learned_accepted += c.rank >= 0 && c.accepted ? 1 : 0;
    candidates.push_back(candidate_json(system, c));
  }
  nlohmann::json timing = nlohmann::json::array();
  std::vector<double> total;
  for (const auto& t : system.place_timings()) {
    timing.push_back({{"submap", t.submap},
                      {"describe_ms", t.describe_ms},
                      {"retrieval_ms", t.retrieval_ms},
                      {"alignment_ms", t.alignment_ms}});
    total.push_back(t.describe_ms + t.retrieval_ms + t.alignment_ms);
  }
  return {{"accepted", accepted},
          {"learned_candidates", learned},
          {"learned_accepted", learned_accepted},
          {"rejected", int(candidates.size()) - accepted},
          {"median_ms_per_submap", total.empty() ? 0.0 : eval::median(total)},
          {"median_verify_ms", verify_ms.empty() ? 0.0 : eval::median(verify_ms)},
          {"candidates", candidates},
          {"per_submap", timing}};
}

/// The learned descriptors' relocalisation candidates of closed unanchored sub-maps (as `loops`).
nlohmann::json relocalisation_candidates_json(const pipeline::System& system) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : system.relocalisation_candidates()) out.push_back(candidate_json(system, c));
  return out;
}

nlohmann::json relocalisation_json(const pipeline::System& system, const pipeline::RelocalisationEvent& r) {
  return {{"frame", r.frame},
          {"submap", r.submap},
          {"target_submap", r.target},
          {"keyframe", system.submaps()[std::size_t(r.submap)].keyframe.frame_index},
          {"target_keyframe", system.submaps()[std::size_t(r.target)].keyframe.frame_index},
          {"feature_inliers", r.feature_inliers},
          {"inlier_fraction", r.inlier_fraction},
          {"T_target_submap", pose_json(r.T_target_submap)},
          {"scores", scores_json(r.scores)},
          {"by", pipeline::to_string(r.by)}};
}

nlohmann::json relocalisations_json(const pipeline::System& system) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : system.relocalisations()) out.push_back(relocalisation_json(system, r));
  return out;
}

/// Verified relocalisations refused as jumps the camera could not have made (accepted: false).
nlohmann::json refused_relocalisations_json(const pipeline::System& system) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [r, why] : system.refused_relocalisations()) {
    nlohmann::json j = relocalisation_json(system, r);
    j["accepted"] = false;
    j["reason"] = why;
    out.push_back(j);
  }
  return out;
}

}  // namespace

std::size_t unanchored_submaps(const pipeline::System& system) {
  std::size_t n = 0;
  for (const auto& s : system.submaps()) n += s.anchored ? 0 : 1;
  return n;
}

nlohmann::json run_summary(const pipeline::System& system, const std::string& dataset) {
  const auto& frames = system.frames();
  const auto totals = column(frames, &pipeline::FrameTiming::total);
  nlohmann::json medians = per_stage(frames, eval::median);
  // Per-frame cost must not grow with the sequence: the first and the last 100 frames side by side.
  const std::size_t k = std::min<std::size_t>(100, totals.size());
  const std::vector<double> first(totals.begin(), totals.begin() + static_cast<std::ptrdiff_t>(k));
  const std::vector<double> last(totals.end() - static_cast<std::ptrdiff_t>(k), totals.end());
  medians["total_first_100"] = eval::median(first);
  medians["total_last_100"] = eval::median(last);
  return {{"dataset", dataset},
          {"frames", frames.size()},
          {"submaps", system.submaps().size()},
          {"loaded_submaps", system.loaded_submaps()},
          {"lost_frames", system.lost_frames()},
          {"tracked_fraction", system.tracked_fraction()},
          {"unanchored_submaps", unanchored_submaps(system)},
          {"largest_map_kept", system.largest_map_kept()},
          {"recovery", recovery_json(frames)},
          {"relocalisations", relocalisations_json(system)},
          {"relocalisation_candidates", relocalisation_candidates_json(system)},
          {"refused_relocalisations", refused_relocalisations_json(system)},
          {"loops", loops_json(system)},
          {"fps", 1000.0 / std::max(1e-6, eval::mean(totals))},
          {"mean_ms", per_stage(frames, eval::mean)},
          {"model_raycasts", frames_with_raycasts(frames)},
          {"median_ms", medians},
          {"map_memory_mb", static_cast<double>(system.map_memory_bytes()) / (1024.0 * 1024.0)},
          {"map_memory", map_memory_json(system)}};
}

nlohmann::json backend_json(const pipeline::System& system, double wait_s) {
  nlohmann::json per_keyframe = nlohmann::json::array();
  std::vector<double> ba_ms, keypoints, matches, inlier_ratio, total_ms;
  int loops = 0, fused = 0;
  nlohmann::json global = nullptr;
  for (const auto& r : system.backend_reports()) {
    if (r.keyframe < 0) {  // the global bundle adjustment at the end
      global = {{"ms", r.ba_ms},
                {"keyframes", r.ba_keyframes},
                {"points", r.ba_points},
                {"observations", r.ba_observations},
                {"outliers", r.ba_outliers},
                {"rms_pixel_whitened", r.ba_rms_pixel},
                {"rms_depth_whitened", r.ba_rms_depth},
                {"usable", r.ba_usable}};
      continue;
    }
    per_keyframe.push_back({{"keyframe", r.keyframe},
                            {"keypoints", r.stats.keypoints},
                            {"with_depth", r.stats.with_depth},
                            {"candidates", r.stats.candidates},
                            {"matches", r.stats.matches},
                            {"inliers", r.stats.inliers},
                            {"new_points", r.stats.new_points},
                            {"refined", r.stats.refined},
                            {"ba_keyframes", r.ba_keyframes},
                            {"ba_points", r.ba_points},
                            {"ba_observations", r.ba_observations},
                            {"ba_outliers", r.ba_outliers},
                            {"ba_usable", r.ba_usable},
                            {"ba_rms_pixel_whitened", r.ba_rms_pixel},
                            {"ba_rms_depth_whitened", r.ba_rms_depth},
                            {"raycast_ms", r.points_ms},
                            {"features_ms", r.features_ms},
                            {"association_ms", r.association_ms},
                            {"loop_constraints", r.loop_constraints},
                            {"loop_fused_points", r.loop_fused_points},
                            {"loop_ms", r.loop_ms},
                            {"ba_ms", r.ba_ms}});
    loops += r.loop_constraints;
    fused += r.loop_fused_points;
    ba_ms.push_back(r.ba_ms);
    keypoints.push_back(r.stats.keypoints);
    if (r.keyframe > 0) {
      matches.push_back(r.stats.matches);
      inlier_ratio.push_back(r.stats.inlier_ratio());
    }
    total_ms.push_back(r.points_ms + r.features_ms + r.association_ms + r.loop_ms + r.ba_ms);
  }
  const auto med = [](const std::vector<double>& v) { return v.empty() ? 0.0 : eval::median(v); };
  return {{"keyframes", per_keyframe.size()},
          {"median_ba_ms", med(ba_ms)},
          {"median_keyframe_ms", med(total_ms)},
          {"median_keypoints", med(keypoints)},
          {"median_matches", med(matches)},
          {"median_inlier_ratio", med(inlier_ratio)},
          {"total_loop_constraints", loops},
          {"total_loop_fused_points", fused},
          {"final_wait_s", wait_s},
          {"global_ba", global},
          {"errors", system.backend_errors()},
          {"per_keyframe", per_keyframe}};
}

int check_against_ground_truth(const io::Dataset& dataset, nlohmann::json& entries, int unchecked) {
  int false_count = 0;
  for (auto& r : entries) {
    if (std::min(r["submap"].get<int>(), r["target_submap"].get<int>()) < unchecked) continue;
    const auto T_world_target = dataset.ground_truth(r["target_keyframe"].get<std::size_t>());
    const auto T_world_submap = dataset.ground_truth(r["keyframe"].get<std::size_t>());
    if (!T_world_target || !T_world_submap) continue;
    // How far apart the two keyframes truly are (for recall: which candidates were true loops at all).
    const PoseError apart = pose_error(*T_world_target, *T_world_submap);
    r["gt_distance_m"] = apart.translation;
    r["gt_angle_deg"] = apart.rotation_deg;
    if (!r.contains("T_target_submap")) continue;
    const std::vector<double> v = r["T_target_submap"].get<std::vector<double>>();
    const Pose estimate = pose_from_tq(Vec3(v[0], v[1], v[2]), Quat(v[6], v[3], v[4], v[5]));  // pose_json's
    const eval::MatchError e = eval::check_match(*T_world_target, *T_world_submap, estimate);
    r["error_m"] = e.translation;
    r["error_deg"] = e.rotation_deg;
    r["false"] = e.wrong;
    const bool accepted = !r.contains("accepted") || r["accepted"].get<bool>();
    false_count += (accepted && e.wrong) ? 1 : 0;
  }
  return false_count;
}

void add_evaluation(const eval::RunEvaluation& e, nlohmann::json& stats) {
  if (!e.ate) {
    stats["ate_not_computed"] = e.ate_not_computed;
    return;
  }
  stats["ate"] = to_json(*e.ate);
  stats["ate_rmse"] = e.ate->translation.rmse;
  if (e.rpe) {
    stats["rpe"] = to_json(*e.rpe);
    stats["rpe_trans_rmse"] = e.rpe->translation.rmse;
  }
  if (e.drift_per_metre) stats["drift_per_metre"] = to_json(*e.drift_per_metre);
  if (e.reconstruction) stats["reconstruction"] = to_json(*e.reconstruction);
}

}  // namespace fdslam::session
