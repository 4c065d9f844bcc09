#include "fdslam/app/config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fdslam/core/error.hpp"
#include "fdslam/io/text_parse.hpp"

namespace fdslam::app {
namespace {

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// Keys of earlier versions that now live elsewhere (a config file that uses one is told where).
const char* moved_to(const std::string& key) {
  static const std::pair<const char*, const char*> kMoved[] = {
      {"pipeline.tracker.photometric_affine", "pipeline.experimental.photometric_affine"},
      {"pipeline.tracker.robust_term_scales", "pipeline.experimental.robust_term_scales"},
      {"pipeline.tracker.residual_scale", "pipeline.experimental.residual_scale"},
      {"pipeline.tsdf.depth_weight_power", "pipeline.experimental.depth_weight_power"},
      {"pipeline.tsdf.depth_weight_near", "pipeline.experimental.depth_weight_near"},
      {"pipeline.recovery.use_features", "pipeline.experimental.recovery_use_features"},
      {"pipeline.wide_search", "pipeline.experimental.wide_search"},
      {"pipeline.loops.min_inlier_fraction", "pipeline.verification.min_inlier_fraction"},
      {"pipeline.relocalisation.min_inlier_fraction", "pipeline.verification.min_inlier_fraction"},
      {"pipeline.place_recognition.min_inlier_fraction", "pipeline.verification.min_inlier_fraction"},
      {"pipeline.place_recognition.reverse_agree_translation", "pipeline.verification.agree_translation"},
      {"pipeline.place_recognition.reverse_agree_rotation_deg", "pipeline.verification.agree_rotation_deg"},
  };
  for (const auto& [from, to] : kMoved)
    if (key == from) return to;
  return nullptr;
}

// Reads a YAML mapping into fields; every key of the mapping must be visited (typos are errors).
class Reader {
 public:
  Reader(YAML::Node node, std::string path, std::string source)
      : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) fail(path_, "must be a mapping");
  }
  template <class T>
  void field(const std::string& key, T& value) {
    known_.insert(key);
    if (const YAML::Node n = get(key); n && !n.IsNull()) value = as<T>(n, key);
  }
  template <class T>
  void optional(const std::string& key, std::optional<T>& value) {
    known_.insert(key);
    if (const YAML::Node n = get(key); n && !n.IsNull()) value = as<T>(n, key);
  }
  template <class T, std::size_t N>
  void array(const std::string& key, std::array<T, N>& value, std::size_t used) {
    known_.insert(key);
    const YAML::Node n = get(key);
    if (!n || n.IsNull()) return;
    const auto v = as<std::vector<T>>(n, key);
    if (v.size() != used) fail(join(path_, key), "must have " + std::to_string(used) + " entries");
    std::copy(v.begin(), v.end(), value.begin());
  }
  template <class F>
  void section(const std::string& key, F&& visit) {
    known_.insert(key);
    Reader child(get(key), join(path_, key), source_);
    visit(child);
    child.finish();
  }
  void comment(const std::string&) {}
  void finish() const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (known_.count(key)) continue;
      if (const char* moved = moved_to(join(path_, key)))
        fail(join(path_, key), std::string("has moved to '") + moved + "'");
      fail(join(path_, key), "is an unknown key");
    }
  }
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw InputError(source_ + ": '" + key + "' " + problem);
  }

 private:
  YAML::Node get(const std::string& key) const { return node_ && node_.IsMap() ? node_[key] : YAML::Node(); }
  template <class T>
  T as(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(join(path_, key), "has the wrong type");
    }
  }
  YAML::Node node_;
  std::string path_, source_;
  std::set<std::string> known_;
};

// Writes fields into a YAML::Emitter, in visiting order.
class Writer {
 public:
  explicit Writer(YAML::Emitter& out) : out_(out) {}
  template <class T>
  void field(const std::string& key, const T& value) {
    out_ << YAML::Key << key << YAML::Value;
    scalar(value);
  }
  template <class T>
  void optional(const std::string& key, const std::optional<T>& value) {
    out_ << YAML::Key << key << YAML::Value;
    if (value)
      scalar(*value);
    else
      out_ << YAML::Null;
  }
  template <class T, std::size_t N>
  void array(const std::string& key, const std::array<T, N>& value, std::size_t used) {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (std::size_t i = 0; i < used; ++i) scalar(value[i]);
    out_ << YAML::EndSeq;
  }
  void comment(const std::string& text) { out_ << YAML::Comment(text); }
  template <class F>
  void section(const std::string& key, F&& visit) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    visit(*this);
    out_ << YAML::EndMap;
  }

 private:
  template <class T, std::size_t N>
  void scalar(const std::array<T, N>& values) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (const auto& v : values) scalar(v);
    out_ << YAML::EndSeq;
  }
  template <class T>
  void scalar(const T& v) {
    if constexpr (std::is_floating_point_v<T>) {
      // Readable, and stable when read back and printed again: 15 digits of a double, 7 of a float (so
      // that 1.2f prints as 1.2, not as the double nearest to it).
      char text[32];
      std::snprintf(text, sizeof(text), std::is_same_v<T, float> ? "%.7g" : "%.15g", static_cast<double>(v));
      out_ << text;
    } else {
      out_ << v;
    }
  }
  YAML::Emitter& out_;
};

// Enumerations travel as their names.
template <class Io, class E, class ToString, class Parse>
void named(Io& io, const std::string& key, E& value, ToString to_name, Parse parse) {
  std::string name = to_name(value);
  io.field(key, name);
  value = parse(name);
}

// Intrinsics travel as [fx, fy, cx, cy] or null.
template <class Io>
void intrinsics(Io& io, std::optional<PinholeCamera>& camera) {
  std::optional<std::array<double, 4>> k;
  if (camera) k = std::array<double, 4>{camera->fx, camera->fy, camera->cx, camera->cy};
  io.optional("intrinsics", k);
  if (!k) return;
  if (!camera) camera = PinholeCamera{};
  camera->fx = (*k)[0];
  camera->fy = (*k)[1];
  camera->cx = (*k)[2];
  camera->cy = (*k)[3];
}

// Distortion travels as [k1, k2, p1, p2, k3] or null.
template <class Io>
void distortion(Io& io, std::optional<Distortion>& d) {
  std::optional<std::array<double, 5>> k;
  if (d) k = d->coefficients();
  io.optional("distortion", k);
  if (k) d = Distortion::from(*k);
}

// The one list of configurable fields, for reading and for writing.
template <class Io>
void visit_dataset(Io& io, io::DatasetConfig& c) {
  named(
      io, "layout", c.layout, [](io::Layout l) { return io::to_string(l); }, io::parse_layout);
  named(
      io, "camera_preset", c.camera_preset, [](io::CameraPreset p) { return io::to_string(p); },
      io::parse_camera_preset);
  intrinsics(io, c.intrinsics);
  distortion(io, c.distortion);
  io.optional("depth_correction", c.depth_correction);
  io.optional("depth_scale", c.depth_scale);
  io.field("max_time_difference", c.max_time_difference);
  io.optional("colour_registered", c.colour_registered);
}

template <class Io>
void visit_synth(Io& io, sim::SynthConfig& c) {
  named(
      io, "scene", c.scene, [](sim::SceneKind k) { return sim::to_string(k); }, sim::parse_scene_kind);
  io.section("random", [&](auto& r) {
    r.field("min_extent", c.random.min_extent);
    r.field("max_extent", c.random.max_extent);
    r.field("min_height", c.random.min_height);
    r.field("max_height", c.random.max_height);
    r.field("min_wall_objects", c.random.min_wall_objects);
    r.field("max_wall_objects", c.random.max_wall_objects);
    r.field("wall_band", c.random.wall_band);
    r.field("clearance", c.random.clearance);
    r.field("repeated_row", c.random.repeated_row);
    named(
        r, "texturing", c.random.texturing, [](sim::Texturing t) { return sim::to_string(t); },
        sim::parse_texturing);
  });
  io.section("building", [&](auto& b) {
    b.field("rooms_per_side", c.building.rooms_per_side);
    b.field("room_width", c.building.room_width);
    b.field("room_depth", c.building.room_depth);
    b.field("corridor_width", c.building.corridor_width);
    b.field("height", c.building.height);
    b.field("door_width", c.building.door_width);
    b.field("wall_thickness", c.building.wall_thickness);
    b.field("revisit", c.building.revisit);
    b.field("max_step", c.building.max_step);
    b.field("identical_rooms", c.building.identical_rooms);
  });
  io.field("frames", c.frames);
  io.field("first_frames", c.first_frames);
  io.field("blackout_begin", c.blackout_begin);
  io.field("blackout_end", c.blackout_end);
  io.field("width", c.width);
  io.field("height", c.height);
  {
    std::optional<Distortion> lens;
    if (!c.distortion.none()) lens = c.distortion;
    distortion(io, lens);
    c.distortion = lens.value_or(Distortion{});
  }
  io.section("camera_effects", [&](auto& e) {
    e.field("exposure_amplitude", c.camera_effects.exposure_amplitude);
    e.field("exposure_period", c.camera_effects.exposure_period);
    e.field("white_balance_amplitude", c.camera_effects.white_balance_amplitude);
    e.field("vignetting", c.camera_effects.vignetting);
  });
  io.field("noise", c.noise);
  io.field("seed", c.seed);
  io.field("fps", c.fps);
  io.field("start_time", c.start_time);
  io.field("depth_scale", c.depth_scale);
  io.section("noise_model", [&](auto& n) {
    auto& m = c.noise_model;
    n.field("lateral_sigma_px", m.lateral_sigma_px);
    n.field("disparity_constant", m.disparity_constant);
    n.field("disparity_sigma_px", m.disparity_sigma_px);
    n.field("disparity_quantum_px", m.disparity_quantum_px);
    n.field("grazing_cos", m.grazing_cos);
    n.field("dropout_ramp_cos", m.dropout_ramp_cos);
    n.field("min_depth", m.min_depth);
    n.field("max_depth", m.max_depth);
    n.field("colour_sigma", m.colour_sigma);
  });
}

template <class Io>
void visit_tsdf(Io& io, map::TsdfConfig& c) {
  io.field("voxel_size", c.voxel_size);
  io.field("truncation", c.truncation);
  io.field("max_weight", c.max_weight);
  io.field("min_depth", c.min_depth);
  io.field("max_depth", c.max_depth);
  io.field("raycast_max_depth", c.raycast_max_depth);
  io.field("raycast_step_factor", c.raycast_step_factor);
  io.field("simd", c.simd);
  io.field("initial_blocks", c.initial_blocks);
}

template <class Io>
void visit_tracker(Io& io, odometry::TrackerConfig& c) {
  io.field("levels", c.levels);
  io.array("iterations", c.iterations,
           static_cast<std::size_t>(std::max(0, std::min(c.levels, odometry::kMaxLevels))));
  io.field("geometric_weight", c.geometric_weight);
  io.field("photometric_weight", c.photometric_weight);
  io.field("photometric_level_factor", c.photometric_level_factor);
  io.field("huber_geometric", c.huber_geometric);
  io.field("huber_photometric", c.huber_photometric);
  io.field("inverse_depth_power", c.inverse_depth_power);
  io.field("photometric_inverse_depth_power", c.photometric_inverse_depth_power);
  io.field("max_correspondence_distance", c.max_correspondence_distance);
  io.field("coarse_distance_factor", c.coarse_distance_factor);
  io.field("max_normal_angle_deg", c.max_normal_angle_deg);
  io.field("coarse_normal_angle_factor", c.coarse_normal_angle_factor);
  io.field("widen_normal_gate", c.widen_normal_gate);
  io.field("normal_spread_factor", c.normal_spread_factor);
  io.field("max_widened_normal_angle_deg", c.max_widened_normal_angle_deg);
  io.field("convergence_translation", c.convergence_translation);
  io.field("convergence_rotation", c.convergence_rotation);
  io.field("min_inliers", c.min_inliers);
  io.field("min_inlier_fraction", c.min_inlier_fraction);
  io.field("max_geometric_rmse", c.max_geometric_rmse);
  io.field("max_photometric_rmse", c.max_photometric_rmse);
  io.field("max_condition_number", c.max_condition_number);
  io.field("max_translation_from_guess", c.max_translation_from_guess);
  io.field("max_rotation_from_guess_deg", c.max_rotation_from_guess_deg);
}

template <class Io>
void visit_orb(Io& io, features::OrbConfig& c) {
  io.field("num_features", c.num_features);
  io.field("scale_factor", c.scale_factor);
  io.field("levels", c.levels);
  io.field("fast_threshold", c.fast_threshold);
  io.field("edge_threshold", c.edge_threshold);
  io.field("max_depth_spread", c.max_depth_spread);
}

template <class Io>
void visit_backend(Io& io, backend::SparseBackendConfig& c) {
  io.field("local_window", c.local_window);
  io.field("final_global_ba", c.final_global_ba);
  io.field("odometry_sigma_translation", c.odometry_sigma_translation);
  io.field("odometry_sigma_rotation", c.odometry_sigma_rotation);
  io.field("feature_sigma_scale", c.feature_sigma_scale);
  io.section("orb", [&](auto& s) { visit_orb(s, c.orb); });
  io.section("association", [&](auto& s) {
    features::AssociationConfig& a = c.map.association;
    s.field("coarse_radius_px", a.coarse.radius_px);
    s.field("coarse_max_hamming", a.coarse.max_hamming);
    s.field("coarse_max_ratio", a.coarse.max_ratio);
    s.field("fine_radius_px", a.fine.radius_px);
    s.field("fine_max_hamming", a.fine.max_hamming);
    s.field("fine_max_ratio", a.fine.max_ratio);
    s.field("max_point_distance", a.max_point_distance);
    s.field("max_neighbours", a.max_neighbours);
    s.field("neighbour_radius", a.neighbour_radius);
    s.field("neighbour_max_angle_deg", a.neighbour_max_angle_deg);
  });
  io.section("culling", [&](auto& s) {
    s.field("min_visible", c.map.culling.min_visible);
    s.field("min_found_ratio", c.map.culling.min_found_ratio);
  });
  io.section("refinement", [&](auto& s) {  // depth_sigma_factor: ba's
    s.field("rounds", c.map.refinement.rounds);
    s.field("iterations", c.map.refinement.iterations);
    s.field("chi2_mono", c.map.refinement.chi2_mono);
    s.field("chi2_rgbd", c.map.refinement.chi2_rgbd);
    s.field("min_inliers", c.map.refinement.min_inliers);
  });
  io.section("loop_fusion", [&](auto& s) {
    s.field("radius_px", c.map.loop_fusion.search.radius_px);
    s.field("max_hamming", c.map.loop_fusion.search.max_hamming);
    s.field("max_ratio", c.map.loop_fusion.search.max_ratio);
    s.field("max_point_distance", c.map.loop_fusion.max_point_distance);
    s.field("neighbours", c.map.loop_fusion.neighbours);
  });
  io.section("ba", [&](auto& s) {
    s.field("max_iterations", c.ba.max_iterations);
    s.field("refine_iterations", c.ba.refine_iterations);
    s.field("depth_sigma_factor", c.ba.depth_sigma_factor);
    s.field("huber_mono", c.ba.huber_mono);
    s.field("huber_rgbd", c.ba.huber_rgbd);
    s.field("chi2_outlier_mono", c.ba.chi2_outlier_mono);
    s.field("chi2_outlier_rgbd", c.ba.chi2_outlier_rgbd);
    s.field("dense_schur_max_keyframes", c.ba.dense_schur_max_keyframes);
    s.field("num_threads", c.ba.num_threads);
  });
}

// Switches that were measured and left off (or on); their records say what each did.
template <class Io>
void visit_experimental(Io& io, pipeline::PipelineConfig& c) {
  io.comment("EXPERIMENTAL: A/B switches measured and left at these values (docs/records/); not for production");
  io.field("photometric_affine", c.tracker.photometric_affine);  // docs/records/camera.md
  io.field("robust_term_scales", c.tracker.robust_term_scales);  // docs/records/tracker.md
  io.section("residual_scale", [&](auto& s) {
    s.field("huber_k", c.tracker.residual_scale.huber_k);
    s.field("min_geometric", c.tracker.residual_scale.min_geometric);
    s.field("min_photometric", c.tracker.residual_scale.min_photometric);
    s.field("min_samples", c.tracker.residual_scale.min_samples);
  });
  io.field("depth_weight_power", c.tsdf.depth_weight_power);  // docs/records/defaults.md
  io.field("depth_weight_near", c.tsdf.depth_weight_near);
  io.field("recovery_use_features", c.recovery.use_features);  // docs/records/relocalisation.md
  io.section("wide_search", [&](auto& s) {
    s.field("enabled", c.wide_search.enabled);
    s.field("translation_step", c.wide_search.translation_step);
    s.field("rotation_step_deg", c.wide_search.rotation_step_deg);
    s.field("rings", c.wide_search.rings);
    s.field("gate_factor", c.wide_search.gate_factor);
  });
  io.section("inject_loops", [&](auto& s) {  // fault injection: scripts/hard_cases.sh
    s.field("every", c.loops.inject.every);
    s.field("translation", c.loops.inject.translation);
    s.field("rotation_deg", c.loops.inject.rotation_deg);
    s.field("skip_verification", c.loops.inject.skip_verification);
  });
}

template <class Io>
void visit_pipeline(Io& io, pipeline::PipelineConfig& c) {
  io.field("model_downscale", c.model_downscale);
  io.section("model_refresh", [&](auto& s) {
    s.field("max_frames", c.model_refresh.max_frames);
    s.field("max_translation", c.model_refresh.max_translation);
    s.field("max_rotation_deg", c.model_refresh.max_rotation_deg);
  });
  io.section("submaps", [&](auto& s) {
    s.field("max_translation", c.submaps.max_translation);
    s.field("max_rotation_deg", c.submaps.max_rotation_deg);
    s.field("handover_frames", c.submaps.handover_frames);
    s.field("handover_min_coverage", c.submaps.handover_min_coverage);
  });
  io.section("tsdf", [&](auto& s) { visit_tsdf(s, c.tsdf); });
  io.section("tracker", [&](auto& s) { visit_tracker(s, c.tracker); });
  io.field("use_backend", c.use_backend);
  io.field("synchronous_backend", c.synchronous_backend);
  io.field("localise_only", c.localise_only);
  io.section("map_memory", [&](auto& s) {
    s.field("compact", c.map_memory.compact);
    s.field("budget_mb", c.map_memory.budget_mb);
    s.field("keep_recent", c.map_memory.keep_recent);
    s.field("spill_folder", c.map_memory.spill_folder);
  });
  io.section("backend", [&](auto& s) { visit_backend(s, c.backend); });
  io.section("loops", [&](auto& s) {
    s.field("enabled", c.loops.enabled);
    s.field("max_distance", c.loops.max_distance);
    s.field("max_angle_deg", c.loops.max_angle_deg);
    s.field("sigma_translation", c.loops.sigma_translation);
    s.field("sigma_rotation", c.loops.sigma_rotation);
    s.field("robust_scale", c.loops.robust_scale);
    s.section("odometry_bound", [&](auto& b) {
      b.field("translation", c.loops.odometry.translation);
      b.field("translation_per_metre", c.loops.odometry.translation_per_metre);
      b.field("rotation_deg", c.loops.odometry.rotation_deg);
      b.field("rotation_deg_per_metre", c.loops.odometry.rotation_deg_per_metre);
    });
  });
  io.section("recovery", [&](auto& s) {
    s.field("enabled", c.recovery.enabled);
    s.field("check_translation", c.recovery.check_translation);
    s.field("check_rotation_deg", c.recovery.check_rotation_deg);
    s.field("agree_translation", c.recovery.agree_translation);
    s.field("agree_rotation_deg", c.recovery.agree_rotation_deg);
    s.field("unconfirmed_min_fraction", c.recovery.unconfirmed_min_fraction);
    s.field("informative_keypoints", c.recovery.informative_keypoints);
    s.field("min_inliers", c.recovery.min_inliers);
    s.field("inlier_threshold", c.recovery.inlier_threshold);
    s.field("max_hamming", c.recovery.max_hamming);
  });
  io.section("place_recognition", [&](auto& s) {
    s.field("enabled", c.place_recognition.enabled);
    s.field("model", c.place_recognition.model);
    s.field("max_points", c.place_recognition.cloud.max_points);
    s.field("candidates", c.place_recognition.candidates);
    s.field("skip_recent", c.place_recognition.skip_recent);
    s.field("min_inliers", c.place_recognition.min_inliers);
    s.field("inlier_threshold", c.place_recognition.inlier_threshold);
  });
  io.section("relocalisation", [&](auto& s) {
    s.field("enabled", c.relocalisation.enabled);
    s.field("every_frames", c.relocalisation.every_frames);
    s.field("min_inliers", c.relocalisation.min_inliers);
    s.field("verify_candidates", c.relocalisation.verify_candidates);
    s.field("max_speed", c.relocalisation.motion.max_speed);
    s.field("max_turn_rate_deg", c.relocalisation.motion.max_turn_rate_deg);
    s.field("jump_translation", c.relocalisation.motion.jump_translation);
    s.field("jump_rotation_deg", c.relocalisation.motion.jump_rotation_deg);
  });
  io.section("verification", [&](auto& s) {
    s.field("min_inlier_fraction", c.verification.min_inlier_fraction);
    s.field("agree_translation", c.verification.agree_translation);
    s.field("agree_rotation_deg", c.verification.agree_rotation_deg);
    s.field("second_look", c.verification.second_look);
    s.field("unlinked_factor", c.verification.unlinked_factor);
    s.field("agree_distance", c.verification.agree_distance);
    s.field("min_agreement", c.verification.min_agreement);
    s.field("free_space_margin", c.verification.free_space_margin);
    s.field("free_space_margin_per_m2", c.verification.free_space_margin_per_m2);
    s.field("max_free_space_violation", c.verification.max_free_space_violation);
    s.field("max_volume_violation", c.verification.max_volume_violation);
    s.field("max_sigma_translation", c.verification.max_sigma_translation);
    s.field("max_sigma_rotation_deg", c.verification.max_sigma_rotation_deg);
  });
  io.section("experimental", [&](auto& s) { visit_experimental(s, c); });
}

template <class Io>
void visit_place(Io& io, eval::PlaceConfig& c) {
  io.section("ransac", [&](auto& s) {
    s.field("inlier_threshold", c.ransac.inlier_threshold);
    s.field("max_iterations", c.ransac.max_iterations);
    s.field("confidence", c.ransac.confidence);
    s.field("edge_length_ratio", c.ransac.edge_length_ratio);
    s.field("min_sample_spread", c.ransac.min_sample_spread);
    s.field("min_inliers", c.ransac.min_inliers);
    s.field("seed", c.ransac.seed);
  });
  io.section("match", [&](auto& s) {
    s.field("max_hamming", c.match.max_hamming);
    s.field("against_every_point", c.match.against_every_point);
  });
  io.section("orb", [&](auto& s) { visit_orb(s, c.orb); });
  io.section("fpfh", [&](auto& s) {
    s.field("voxel", c.fpfh.voxel);
    s.field("normal_radius", c.fpfh.normal_radius);
    s.field("feature_radius", c.fpfh.feature_radius);
    s.field("max_depth", c.fpfh.max_depth);
  });
}

template <class Io>
void visit_train(Io& io, place::TrainConfig& c) {
  io.section("net", [&](auto& s) {
    s.field("k_local", c.net.k_local);
    s.field("local_dim", c.net.local_dim);
    s.field("keypoints", c.net.keypoints);
    s.field("nms_radius", c.net.nms_radius);
    s.field("k_global", c.net.k_global);
    s.field("global_hidden", c.net.global_hidden);
    s.field("vlad_dim", c.net.vlad_dim);
    s.field("clusters", c.net.clusters);
    s.field("global_dim", c.net.global_dim);
    s.field("offset_scale", c.net.offset_scale);
    s.field("neighbourhood_local", c.net.neighbourhood_local);
    s.field("global_on_keypoints", c.net.global_on_keypoints);
  });
  io.section("local", [&](auto& s) {
    s.field("epochs", c.local.epochs);
    s.field("pairs_per_batch", c.local.pairs_per_batch);
    s.field("steps_per_epoch", c.local.steps_per_epoch);
    s.field("anchors", c.local.anchors);
    s.field("min_overlap", c.local.min_overlap);
    s.field("max_overlap", c.local.max_overlap);
    s.field("positive_radius", c.local.positive_radius);
    s.field("negative_radius", c.local.negative_radius);
    s.field("margin", c.local.margin);
    s.field("negative_weight", c.local.negative_weight);
    s.field("saliency_weight", c.local.saliency_weight);
    s.field("learning_rate", c.local.learning_rate);
  });
  io.section("global", [&](auto& s) {
    s.field("epochs", c.global.epochs);
    s.field("steps_per_epoch", c.global.steps_per_epoch);
    s.field("positives", c.global.positives);
    s.field("negatives", c.global.negatives);
    s.field("same_sequence_negatives", c.global.same_sequence_negatives);
    s.field("positive_overlap", c.global.positive_overlap);
    s.field("negative_overlap", c.global.negative_overlap);
    s.field("margin1", c.global.margin1);
    s.field("margin2", c.global.margin2);
    s.field("learning_rate", c.global.learning_rate);
  });
  io.section("augment", [&](auto& s) {
    s.field("yaw", c.augment.yaw);
    s.field("tilt_sigma", c.augment.tilt_sigma);
    s.field("tilt_clip", c.augment.tilt_clip);
    s.field("jitter_sigma", c.augment.jitter_sigma);
    s.field("jitter_clip", c.augment.jitter_clip);
    s.field("colour_sigma", c.augment.colour_sigma);
  });
  io.field("weight_decay", c.weight_decay);
  io.field("seed", c.seed);
}

template <class Io>
void visit_eval(Io& io, AppConfig& c) {
  io.section("ate", [&](auto& s) {
    s.field("max_time_difference", c.ate.max_time_difference);
    s.field("offset", c.ate.offset);
    s.field("scale", c.ate.scale);
    s.field("estimate_scale", c.ate.estimate_scale);
  });
  io.section("rpe", [&](auto& s) {
    s.field("delta", c.rpe.delta);
    named(
        s, "delta_unit", c.rpe.unit, [](eval::DeltaUnit u) { return eval::to_string(u); },
        eval::parse_delta_unit);
    s.field("offset", c.rpe.offset);
    s.field("scale", c.rpe.scale);
  });
  io.section("recon", [&](auto& s) {
    s.field("samples", c.recon.samples);
    s.field("completeness_threshold", c.recon.completeness_threshold);
    s.field("seed", c.recon.seed);
  });
  io.section("reloc", [&](auto& s) {
    s.field("min_rotation", c.reloc.min_rotation);
    s.field("min_translation", c.reloc.min_translation);
    s.field("success_rotation", c.reloc.success_rotation);
    s.field("success_translation", c.reloc.success_translation);
    s.field("max_pairs", c.reloc.max_pairs);
    s.field("seed", c.reloc.seed);
    s.section("covisibility", [&](auto& v) {
      v.field("alpha", c.reloc.covisibility.alpha);
      v.field("depth_tolerance", c.reloc.covisibility.depth_tolerance);
      v.field("cell", c.reloc.covisibility.cell);
    });
  });
}

template <class Io>
void visit(Io& io, AppConfig& c) {
  io.section("dataset", [&](auto& s) { visit_dataset(s, c.dataset); });
  io.section("pipeline", [&](auto& s) { visit_pipeline(s, c.pipeline); });
  io.section("synth", [&](auto& s) { visit_synth(s, c.synth); });
  io.section("place", [&](auto& s) { visit_place(s, c.place); });
  io.section("train", [&](auto& s) { visit_train(s, c.train); });
  io.section("fragments", [&](auto& s) {
    s.field("frames_per_fragment", c.fragments.frames_per_fragment);
    s.section("cloud", [&](auto& k) {
      k.field("max_points", c.fragments.cloud.max_points);
      k.field("min_points", c.fragments.cloud.min_points);
      k.field("min_leaf", c.fragments.cloud.min_leaf);
    });
  });
  io.section("eval", [&](auto& s) { visit_eval(s, c); });
}

}  // namespace

AppConfig parse_config(const std::string& yaml, const std::string& source, AppConfig base) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": not valid YAML (" + e.what() + ")");
  }
  if (!root || root.IsNull()) return base;  // an empty file keeps the defaults
  Reader reader(root, "", source);
  visit(reader, base);
  reader.finish();
  return base;
}

AppConfig load_config(const std::string& path) {
  return parse_config(io::read_text_file(path), path);
}

std::string to_yaml(const AppConfig& config) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  Writer writer(out);
  AppConfig copy = config;  // visit() takes fields by reference for reading; writing leaves them unchanged
  visit(writer, copy);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

namespace {

/// Exactly N numbers separated by commas or spaces, or nullopt.
template <std::size_t N>
std::optional<std::array<double, N>> parse_numbers(const std::string& text) {
  const auto fields = io::split_fields(text);
  std::array<double, N> v{};
  if (fields.size() != N) return std::nullopt;
  for (std::size_t i = 0; i < N; ++i)
    if (!io::parse_double(fields[i], v[i])) return std::nullopt;
  return v;
}

}  // namespace

Distortion parse_distortion(const std::string& text) {
  const auto v = parse_numbers<5>(text);
  if (!v || !std::all_of(v->begin(), v->end(), [](double x) { return std::isfinite(x); }))
    throw InputError("distortion '" + text + "' must be five numbers k1,k2,p1,p2,k3");
  return Distortion::from(*v);
}

PinholeCamera parse_intrinsics(const std::string& text) {
  const auto v = parse_numbers<4>(text);
  if (!v) throw InputError("intrinsics '" + text + "' must be four numbers fx,fy,cx,cy");
  PinholeCamera cam;
  cam.fx = (*v)[0];
  cam.fy = (*v)[1];
  cam.cx = (*v)[2];
  cam.cy = (*v)[3];
  return cam;
}

}  // namespace fdslam::app
