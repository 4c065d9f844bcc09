#include "fdslam/app/config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fdslam/core/config_fields.hpp"
#include "fdslam/core/error.hpp"
#include "fdslam/eval/eval_fields.hpp"
#include "fdslam/io/dataset_fields.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/pipeline/pipeline_fields.hpp"
#include "fdslam/place_eval/place_eval_fields.hpp"
#include "fdslam/sim/synth_fields.hpp"
#include "fdslam/training/training_fields.hpp"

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

// Reads a YAML mapping into fields; every key of the mapping must be visited (typos are errors), and each
// value the file sets must keep its field's bound, as each relation (check) must once its fields are read.
class Reader {
 public:
  Reader(YAML::Node node, std::string path, std::string source)
      : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) fail(path_, "must be a mapping");
  }
  template <class T>
  void field(const std::string& key, T& value) {
    read(key, value);
  }
  template <class T>
  void field(const std::string& key, T& value, const Bound& bound) {
    if (read(key, value)) keep(key, value, bound);
  }
  template <class T>
  void optional(const std::string& key, std::optional<T>& value) {
    if (T v{}; read(key, v)) value = std::move(v);
  }
  template <class T>
  void optional(const std::string& key, std::optional<T>& value, const Bound& bound) {
    optional(key, value);
    if (value) keep(key, *value, bound);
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
  template <class T, std::size_t N>
  void array(const std::string& key, std::array<T, N>& value, std::size_t used, const Bound& bound) {
    array(key, value, used);
    for (std::size_t i = 0; i < used && i < N; ++i)
      keep(key + "[" + std::to_string(i) + "]", value[i], bound);
  }
  /// A relation between fields, checked once they are read (the file's values over the defaults).
  void check(bool ok, const std::string& key, const std::string& problem) const {
    if (!ok) fail(join(path_, key), problem);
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
  /// Reads the key's value when the file sets it; whether it did.
  template <class T>
  bool read(const std::string& key, T& value) {
    known_.insert(key);
    const YAML::Node n = get(key);
    if (!n || n.IsNull()) return false;
    value = as<T>(n, key);
    return true;
  }
  template <class T>
  void keep(const std::string& key, const T& value, const Bound& bound) const {
    if (!bound.admits(value)) fail(join(path_, key), refusal(bound, value));
  }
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

// Writes fields into a YAML::Emitter, in visiting order. Bounds and checks are not its business.
class Writer {
 public:
  explicit Writer(YAML::Emitter& out) : out_(out) {}
  template <class T>
  void field(const std::string& key, const T& value, const Bound& = finite) {
    out_ << YAML::Key << key << YAML::Value;
    scalar(value);
  }
  template <class T>
  void optional(const std::string& key, const std::optional<T>& value, const Bound& = finite) {
    out_ << YAML::Key << key << YAML::Value;
    if (value)
      scalar(*value);
    else
      out_ << YAML::Null;
  }
  template <class T, std::size_t N>
  void array(const std::string& key, const std::array<T, N>& value, std::size_t used, const Bound& = finite) {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (std::size_t i = 0; i < used; ++i) scalar(value[i]);
    out_ << YAML::EndSeq;
  }
  void comment(const std::string& text) { out_ << YAML::Comment(text); }
  void check(bool, const std::string&, const std::string&) {}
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

// The configuration file: each section's fields, with their bounds, are listed beside its struct (the
// *_fields.hpp headers); reading, writing and validating walk the same lists.
template <class Io>
void visit(Io& io, AppConfig& c) {
  io.section("dataset", [&](auto& s) { io::visit(s, c.dataset); });
  io.section("pipeline", [&](auto& s) { pipeline::visit(s, c.pipeline); });
  io.section("synth", [&](auto& s) { sim::visit(s, c.synth); });
  io.section("place", [&](auto& s) { eval::visit(s, c.place); });
  io.section("train", [&](auto& s) { place::visit(s, c.train); });
  io.section("fragments", [&](auto& s) { eval::visit(s, c.fragments); });
  io.section("eval", [&](auto& s) {
    s.section("ate", [&](auto& e) { eval::visit(e, c.ate); });
    s.section("rpe", [&](auto& e) { eval::visit(e, c.rpe); });
    s.section("recon", [&](auto& e) { eval::visit(e, c.recon); });
    s.section("reloc", [&](auto& e) { eval::visit(e, c.reloc); });
  });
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
