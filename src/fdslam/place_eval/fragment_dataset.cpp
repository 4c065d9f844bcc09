#include "fdslam/place_eval/fragment_dataset.hpp"

#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/io/ply.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/map/tsdf_volume.hpp"
#include "fdslam/place_eval/place_eval_fields.hpp"

namespace fdslam::eval {

namespace {

TriangleMesh as_mesh(const place::ColouredCloud& cloud) {
  TriangleMesh m;
  m.vertices = cloud.points;
  m.normals = cloud.normals;
  for (const Vec3f& c : cloud.colours)
    m.colours.push_back((c * 255.0f).array().round().min(255.0f).max(0.0f).cast<std::uint8_t>().matrix());
  return m;
}

nlohmann::json pose_json(const Pose& T) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return rows;
}

}  // namespace

void FragmentConfig::validate(const std::string& what) const {
  validate_fields(what, *this);
}

void add_fragments(const io::Dataset& dataset, const std::string& name, const std::string& out_dir,
                   const FragmentSettings& settings, FragmentDataset& out, const FragmentProgress& progress) {
  const FragmentConfig& config = settings.fragments;
  config.validate("fragments");
  settings.tsdf.validate("fragments: tsdf");
  settings.covisibility.validate("fragments: covisibility");
  if (!dataset.has_ground_truth())
    throw InputError(dataset.root() + ": fragments need ground-truth poses, and this data set has none");
  io::make_folder((std::filesystem::path(out_dir) / "clouds").string());
  const std::size_t n = config.frames_per_fragment;
  const std::size_t total = (dataset.size() + n - 1) / n;
  const std::size_t first_of_sequence = out.fragments.size();
  std::vector<cv::Mat> middle_depth;
  for (std::size_t k = 0; k < total; ++k) {
    map::TsdfVolume volume(settings.tsdf);
    Fragment f;
    f.sequence = name;
    f.first_frame = k * n;
    std::optional<Pose> T_world_first;
    cv::Mat middle;
    for (std::size_t i = f.first_frame; i < std::min(dataset.size(), f.first_frame + n); ++i) {
      const RgbdFrame frame = dataset.frame(i);
      if (!frame.T_world_camera) break;  // a gap in the ground truth ends the fragment
      if (!T_world_first) T_world_first = *frame.T_world_camera;
      volume.integrate(frame, dataset.camera(), T_world_first->inverse() * *frame.T_world_camera);
      f.last_frame = i;
      if (i == f.first_frame + n / 2 || middle.empty()) {
        middle = frame.depth;
        f.middle_frame = i;
      }
    }
    if (progress) progress(name, k + 1, total);
    if (!T_world_first) {
      out.skipped.push_back(name + " frames from " + std::to_string(f.first_frame) + ": no ground truth");
      continue;
    }
    const place::CloudExtraction e = place::extract_cloud(volume, config.cloud);
    if (e.status != place::CloudStatus::Ok) {
      out.skipped.push_back(name + " frames " + std::to_string(f.first_frame) + "-" +
                            std::to_string(f.last_frame) + ": cloud of " + std::to_string(e.cloud.size()) +
                            " points, under " + std::to_string(config.cloud.min_points));
      continue;
    }
    f.T_world_fragment = *T_world_first;
    f.points = e.cloud.size();
    f.cloud_file = "clouds/" + name + "_" + std::to_string(k) + ".ply";
    io::write_ply((std::filesystem::path(out_dir) / f.cloud_file).string(), as_mesh(e.cloud));
    out.fragments.push_back(f);
    middle_depth.push_back(middle);
  }
  // Overlaps of the middle frames, at their ground-truth relative poses.
  for (std::size_t i = first_of_sequence; i < out.fragments.size(); ++i)
    for (std::size_t j = i + 1; j < out.fragments.size(); ++j) {
      const Pose T_w_i = *dataset.ground_truth(out.fragments[i].middle_frame);
      const Pose T_w_j = *dataset.ground_truth(out.fragments[j].middle_frame);
      const cv::Mat& di = middle_depth[i - first_of_sequence];
      const cv::Mat& dj = middle_depth[j - first_of_sequence];
      FragmentOverlap o{i, j, 0.0, 0.0};
      o.a_in_b =
          covisibility(di, dj, dataset.camera(), T_w_i.inverse() * T_w_j, settings.covisibility).fraction();
      o.b_in_a =
          covisibility(dj, di, dataset.camera(), T_w_j.inverse() * T_w_i, settings.covisibility).fraction();
      out.overlaps.push_back(o);
    }
}

void write_index(const std::string& out_dir, const FragmentSettings& settings, const FragmentDataset& data) {
  const FragmentConfig& config = settings.fragments;
  nlohmann::json j;
  j["format"] = "fdslam fragments 1";
  j["frames_per_fragment"] = config.frames_per_fragment;
  j["voxel_size"] = settings.tsdf.voxel_size;
  j["max_points"] = config.cloud.max_points;
  j["covisibility"] = {{"alpha", settings.covisibility.alpha},
                       {"depth_tolerance", settings.covisibility.depth_tolerance},
                       {"cell", settings.covisibility.cell}};
  j["fragments"] = nlohmann::json::array();
  for (const Fragment& f : data.fragments)
    j["fragments"].push_back({{"sequence", f.sequence},
                              {"first_frame", f.first_frame},
                              {"last_frame", f.last_frame},
                              {"middle_frame", f.middle_frame},
                              {"points", f.points},
                              {"cloud", f.cloud_file},
                              {"T_world_fragment", pose_json(f.T_world_fragment)}});
  j["overlaps"] = nlohmann::json::array();
  for (const FragmentOverlap& o : data.overlaps) j["overlaps"].push_back({o.a, o.b, o.a_in_b, o.b_in_a});
  j["skipped"] = data.skipped;
  io::write_text_file((std::filesystem::path(out_dir) / "index.json").string(), j.dump(1) + "\n");
}

namespace {

Pose pose_from_json(const nlohmann::json& rows, const std::string& what) {
  Mat4 m;
  if (!rows.is_array() || rows.size() != 4) throw InputError(what + ": a pose must be 4 rows of 4 numbers");
  for (int r = 0; r < 4; ++r) {
    if (!rows[r].is_array() || rows[r].size() != 4)
      throw InputError(what + ": a pose must be 4 rows of 4 numbers");
    for (int c = 0; c < 4; ++c) m(r, c) = rows[r][c].get<double>();
  }
  return Pose(m);
}

place::ColouredCloud cloud_from_ply(const std::string& path) {
  const TriangleMesh mesh = io::read_ply(path);
  if (mesh.colours.size() != mesh.vertices.size())
    throw InputError(path + ": a training cloud needs a colour per point");
  place::ColouredCloud c;
  c.points = mesh.vertices;
  c.normals = mesh.normals;
  for (const auto& rgb : mesh.colours) c.colours.push_back(rgb.cast<float>() / 255.0f);
  return c;
}

}  // namespace

place::TrainingSet load_training_set(const std::vector<std::string>& folders) {
  place::TrainingSet set;
  std::map<std::string, int> sequences;
  for (const std::string& folder : folders) {
    const std::string index = (std::filesystem::path(folder) / "index.json").string();
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(io::read_text_file(index));
      if (j.at("format").get<std::string>() != "fdslam fragments 1")
        throw InputError(index + ": not an fdslam fragment index (format '" + j.at("format").dump() + "')");
      const std::size_t first = set.clouds.size();
      for (const auto& f : j.at("fragments")) {
        place::TrainingCloud c;
        const std::string seq = folder + "/" + f.at("sequence").get<std::string>();
        c.sequence = sequences.emplace(seq, int(sequences.size())).first->second;
        c.name = (std::filesystem::path(folder) / f.at("cloud").get<std::string>()).string();
        c.T_world_cloud = pose_from_json(f.at("T_world_fragment"), index);
        c.cloud = cloud_from_ply(c.name);
        set.clouds.push_back(std::move(c));
      }
      const std::size_t count = set.clouds.size() - first;
      for (const auto& o : j.at("overlaps")) {
        const std::size_t a = o.at(0).get<std::size_t>(), b = o.at(1).get<std::size_t>();
        if (a >= count || b >= count)
          throw InputError(index + ": an overlap names fragment " + std::to_string(std::max(a, b)) + " of " +
                           std::to_string(count));
        set.overlaps.push_back({first + a, first + b, o.at(2).get<double>(), o.at(3).get<double>()});
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError(index + ": malformed fragment index (" + e.what() + ")");
    }
  }
  return set;
}

}  // namespace fdslam::eval
