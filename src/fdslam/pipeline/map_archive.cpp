#include "fdslam/pipeline/map_archive.hpp"

#include <cstdio>
#include <filesystem>

#include <xxhash.h>
#include <nlohmann/json.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/io/binary_file.hpp"
#include "fdslam/io/image_io.hpp"
#include "fdslam/io/text_parse.hpp"

namespace fdslam::pipeline {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "fdslam-map";
constexpr double kDepthScale = 5000.0;  // keyframe depth PNG units per metre (TUM's)

std::string hex_xxh64(const std::vector<std::uint8_t>& bytes) {
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx",
                static_cast<unsigned long long>(XXH64(bytes.data(), bytes.size(), 0)));
  return text;
}

json pose_json(const Pose& T) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) rows.push_back(T.matrix()(r, c));
  return rows;  // row-major 4x4
}

Pose pose_of(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 16) throw InputError(what + ": a pose must be 16 numbers (row-major 4x4)");
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = j.at(std::size_t(4 * r + c)).get<double>();
  if (!T.matrix().allFinite()) throw InputError(what + ": the pose is not finite");
  return T;
}

/// Writes `bytes` as `name` in `folder` and returns its manifest entry (name, bytes, xxh64).
json write_entry(const std::string& folder, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  io::write_binary_file_atomically(folder + "/" + name, bytes);
  return {{"name", name}, {"bytes", bytes.size()}, {"xxh64", hex_xxh64(bytes)}};
}

/// The bytes of a manifest entry's file, checked against its size and checksum.
std::vector<std::uint8_t> read_entry(const std::string& folder, const json& entry) {
  const std::string path = folder + "/" + entry.at("name").get<std::string>();
  std::vector<std::uint8_t> bytes = io::read_binary_file(path);
  const auto expected = entry.at("bytes").get<std::uint64_t>();
  if (bytes.size() != expected)
    throw InputError(path + ": " + std::to_string(bytes.size()) + " bytes where the manifest says " +
                     std::to_string(expected) + " (truncated or replaced)");
  if (hex_xxh64(bytes) != entry.at("xxh64").get<std::string>())
    throw InputError(path + ": its checksum differs from the manifest's (corrupted or replaced)");
  return bytes;
}

json submap_json(const Submap& s, const std::string& folder, const map::VolumeCodecConfig& codec) {
  const std::string id = std::to_string(s.id);
  json j = {{"id", s.id},
            {"T_world_submap", pose_json(s.T_world_submap)},
            {"first_frame", s.first_frame},
            {"last_frame", s.last_frame},
            {"anchored", s.anchored},
            {"started_lost", s.started_lost},
            {"keyframe", {{"frame_index", s.keyframe.frame_index}, {"timestamp", s.keyframe.timestamp}}}};
  j["volume"] = write_entry(folder, "submap_" + id + ".tsdf", map::encode_volume(*s.volume->pin(), codec));
  const std::string colour = "keyframe_" + id + ".png", depth = "keyframe_" + id + ".depth.png";
  const KeyframeImages::Images images =
      s.keyframe.images ? s.keyframe.images->get() : KeyframeImages::Images{};
  if (!images.colour.empty())
    j["keyframe"]["colour"] =
        write_entry(folder, colour, io::encode_colour_png(images.colour, folder + "/" + colour));
  if (!images.depth.empty())
    j["keyframe"]["depth"] =
        write_entry(folder, depth, io::encode_depth_png(images.depth, kDepthScale, folder + "/" + depth));
  return j;
}

Submap submap_of(const json& j, const std::string& folder, const map::TsdfConfig& tsdf) {
  Submap s;
  s.id = j.at("id").get<int>();
  const std::string what = folder + "/manifest.json: sub-map " + std::to_string(s.id);
  s.T_world_submap = pose_of(j.at("T_world_submap"), what);
  s.first_frame = j.at("first_frame").get<std::size_t>();
  s.last_frame = j.at("last_frame").get<std::size_t>();
  s.anchored = j.at("anchored").get<bool>();
  s.started_lost = j.at("started_lost").get<bool>();
  const json& kf = j.at("keyframe");
  s.keyframe.frame_index = kf.at("frame_index").get<std::size_t>();
  s.keyframe.timestamp = kf.at("timestamp").get<double>();
  const json& volume = j.at("volume");
  std::vector<std::uint8_t> bytes = read_entry(folder, volume);
  // Decoded once to check it whole and learn its geometry, then kept compact (the saved bytes) until read.
  const std::string name = folder + "/" + volume.at("name").get<std::string>();
  const map::TsdfConfig stored = map::decode_volume(bytes.data(), bytes.size(), name, tsdf).config();
  s.volume = std::make_shared<map::VolumeHandle>(std::move(bytes), name, stored);
  KeyframeImages::Images images;
  if (kf.contains("colour")) {
    const std::string path = folder + "/" + kf["colour"].at("name").get<std::string>();
    images.colour = io::decode_colour(read_entry(folder, kf["colour"]), path);
  }
  if (kf.contains("depth")) {
    const std::string path = folder + "/" + kf["depth"].at("name").get<std::string>();
    images.depth = io::decode_depth(read_entry(folder, kf["depth"]), kDepthScale, path);
  }
  s.keyframe.images = std::make_shared<KeyframeImages>(std::move(images.colour), std::move(images.depth));
  return s;
}

}  // namespace

map::TsdfConfig with_map_geometry(map::TsdfConfig tsdf, const MapArchive& map) {
  for (const Submap& s : map.submaps) {
    if (!s.volume) continue;
    const map::TsdfConfig& stored = s.volume->config();
    tsdf.voxel_size = stored.voxel_size;
    tsdf.truncation = stored.truncation;
    tsdf.max_weight = stored.max_weight;
    break;
  }
  return tsdf;
}

bool is_saved_map_file(const std::string& name) {
  const auto ends = [&](const std::string& tail) {
    return name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return name == "manifest.json" || ends(".tmp") || (name.rfind("submap_", 0) == 0 && ends(".tsdf")) ||
         (name.rfind("keyframe_", 0) == 0 && ends(".png"));
}

std::uintmax_t save_map(const std::vector<Submap>& submaps, const PinholeCamera& camera,
                        const std::string& folder, const map::VolumeCodecConfig& codec,
                        const std::string& dataset) {
  io::make_folder(folder);
  std::error_code ec;
  std::filesystem::remove(folder + "/manifest.json", ec);  // until the new one is written, no save is there
  json manifest = {{"format", kFormat},
                   {"format_version", kMapFormatVersion},
                   {"camera",
                    {{"width", camera.width},
                     {"height", camera.height},
                     {"fx", camera.fx},
                     {"fy", camera.fy},
                     {"cx", camera.cx},
                     {"cy", camera.cy}}},
                   {"dataset", dataset},
                   {"submaps", json::array()}};
  std::uintmax_t bytes = 0;
  for (const Submap& s : submaps) {
    if (!s.volume) continue;
    json j = submap_json(s, folder, codec);
    bytes += j["volume"]["bytes"].get<std::uintmax_t>();
    for (const char* image : {"colour", "depth"})
      if (j["keyframe"].contains(image)) bytes += j["keyframe"][image]["bytes"].get<std::uintmax_t>();
    manifest["submaps"].push_back(std::move(j));
  }
  const std::string text = manifest.dump(2) + "\n";
  io::write_text_file_atomically(folder + "/manifest.json", text);
  return bytes + text.size();
}

MapArchive load_map(const std::string& folder, const map::TsdfConfig& tsdf) {
  const std::string path = folder + "/manifest.json";
  if (!std::filesystem::exists(path))
    throw InputError(folder + ": no manifest.json (not a saved map, or a save that did not finish)");
  try {
    const json manifest = json::parse(io::read_text_file(path));
    if (manifest.value("format", "") != kFormat) throw InputError(path + ": not an fdslam map manifest");
    const int version = manifest.at("format_version").get<int>();
    if (version != kMapFormatVersion)
      throw InputError(path + ": map format version " + std::to_string(version) +
                       "; this build reads version " + std::to_string(kMapFormatVersion) + " only");
    MapArchive archive;
    const json& c = manifest.at("camera");
    archive.camera.width = c.at("width").get<int>();
    archive.camera.height = c.at("height").get<int>();
    archive.camera.fx = c.at("fx").get<double>();
    archive.camera.fy = c.at("fy").get<double>();
    archive.camera.cx = c.at("cx").get<double>();
    archive.camera.cy = c.at("cy").get<double>();
    archive.dataset = manifest.value("dataset", "");
    for (const json& s : manifest.at("submaps")) archive.submaps.push_back(submap_of(s, folder, tsdf));
    return archive;
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed (" + e.what() + ")");
  }
}

}  // namespace fdslam::pipeline
