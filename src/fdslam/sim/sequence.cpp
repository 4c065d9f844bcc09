#include "fdslam/sim/sequence.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include "fdslam/core/error.hpp"
#include "fdslam/io/image_io.hpp"
#include "fdslam/io/ply.hpp"
#include "fdslam/io/text_parse.hpp"
#include "fdslam/io/trajectory_io.hpp"
#include "fdslam/sim/random_scene.hpp"
#include "fdslam/sim/render.hpp"
#include "fdslam/sim/scene_mesh.hpp"
#include "fdslam/sim/trajectory.hpp"

namespace fdslam::sim {
namespace fs = std::filesystem;
namespace {

std::string file_list(const SynthConfig& config, const std::string& title, const std::string& folder) {
  std::ostringstream s;
  s << "# " << title << "\n# synthetic sequence written by fdslam (see SOURCE.txt)\n# timestamp filename\n";
  for (std::size_t i = 0; i < config.written_frames(); ++i) {
    const std::string ts = frame_timestamp(config, i);
    s << ts << " " << folder << "/" << ts << ".png\n";
  }
  return s.str();
}

std::string associations(const SynthConfig& config) {
  std::ostringstream s;
  for (std::size_t i = 0; i < config.written_frames(); ++i) {
    const std::string ts = frame_timestamp(config, i);
    s << ts << " rgb/" << ts << ".png " << ts << " depth/" << ts << ".png\n";
  }
  return s.str();
}

/// "fx fy cx cy" and, with a distortion, " k1 k2 p1 p2 k3" (the readers' camera.txt format).
std::string camera_line(const PinholeCamera& c, const Distortion& d) {
  char buffer[320];
  if (d.none())
    std::snprintf(buffer, sizeof(buffer), "%.9g %.9g %.9g %.9g\n", c.fx, c.fy, c.cx, c.cy);
  else
    std::snprintf(buffer, sizeof(buffer), "%.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", c.fx, c.fy, c.cx,
                  c.cy, d.k1, d.k2, d.p1, d.p2, d.k3);
  return buffer;
}

std::string scene_text(const SynthConfig& config) {
  if (config.scene == SceneKind::Default)
    return "Scene: 6 m x 5 m x 3 m room (x in [-3, 3], y in [-2.5, 2.5], z in [0, 3], z up) with boxes (some "
           "rotated\nabout the vertical), spheres and vertical cylinders; procedural non-repeating textures "
           "(value-noise fBm,\nwarped stripes, blobs) as functions of the 3-D surface point; Lambertian "
           "shading, "
           "one point light.\n";
  std::ostringstream s;
  if (config.scene == SceneKind::Building) {
    const BuildingConfig& b = config.building;
    s << "Scene: a building of " << 2 * b.rooms_per_side << " rooms (" << b.room_width << " m x "
      << b.room_depth << " m) in two rows on either side of a " << b.corridor_width << " m corridor, "
      << b.height << " m high (x along the corridor, z up), each room entered through a " << b.door_width
      << " m door and furnished along its walls" << (b.identical_rooms ? ", every room alike" : "")
      << "; textured surfaces; Lambertian shading, one point light.\n";
    return s.str();
  }
  const RandomSceneConfig& r = config.random;
  s << "Scene: a random room drawn from the seed (" << r.min_extent << "-" << r.max_extent << " m wide, "
    << r.min_height << "-" << r.max_height << " m high, z up), " << r.min_wall_objects << "-"
    << r.max_wall_objects
    << " boxes and cylinders along the walls, a table with a sphere and a cylinder in the middle"
    << (r.repeated_row ? ", a row of identical boxes in different colours" : "") << "; surfaces "
    << to_string(r.texturing) << "; Lambertian shading, one point light. scene_mesh.ply gives its size.\n";
  return s.str();
}

std::string source_text(const SynthConfig& config, const TriangleMesh& mesh) {
  const NoiseModel& m = config.noise_model;
  std::ostringstream s;
  s << "fdslam synthetic RGB-D sequence (fdslam::sim), deterministic.\n"
    << scene_text(config) << "Rendering: ray casting of the analytic primitives; depth is z-depth.\n"
    << (config.scene == SceneKind::Building
            ? std::string(
                  "Trajectory: along the corridor and once round each room, then (revisit) back through "
                  "the rooms\nin reverse order, constant speed. groundtruth.txt holds")
            : std::string(
                  "Trajectory: closed loop around the room centre with 3 small loops, constant speed; the "
                  "last pose equals\nthe first. groundtruth.txt holds"))
    << " T_world_camera (camera x right, y down, z forward).\n"
    << "Frames: " << config.written_frames() << " of a " << config.frames << "-frame loop at " << config.fps
    << " Hz, " << config.width << "x" << config.height << ", intrinsics fx fy cx cy"
    << (config.distortion.none() ? "" : " k1 k2 p1 p2 k3") << " = "
    << camera_line(config.camera(), config.distortion) << "Depth PNG: 16-bit, " << config.depth_scale
    << " units per metre, 0 = invalid.\nSeed: " << config.seed
    << (config.scene == SceneKind::Random ? " (room, textures and noise).\n" : " (textures and noise).\n");
  if (config.noise)
    s << "Noise: on, after Handa et al., ICRA 2014 (ICL-NUIM): lateral lookup shift sigma "
      << m.lateral_sigma_px << " px; disparity = " << m.disparity_constant << " / z with N(0, "
      << m.disparity_sigma_px << ") px noise, quantised to " << m.disparity_quantum_px
      << " px; dropouts where cos(incidence) < " << m.grazing_cos << " (random up to " << m.dropout_ramp_cos
      << "); valid depth " << m.min_depth << "-" << m.max_depth << " m; colour noise sigma " << m.colour_sigma
      << " levels.\n";
  else
    s << "Noise: off (exact depth and colour).\n";
  if (const CameraEffects& e = config.camera_effects; e.any())
    s << "Camera effects: exposure log-gain amplitude " << e.exposure_amplitude << " (period "
      << e.exposure_period << " s), white balance " << e.white_balance_amplitude << ", vignetting "
      << e.vignetting << ".\n";
  s << "scene_mesh.ply: ground-truth surface, " << mesh.vertices.size() << " vertices, "
    << mesh.triangles.size()
    << " triangles; curved surfaces within 0.4 mm of the analytic ones, planar faces exact.\n";
  return s.str();
}

/// Renders and writes frames [begin, end) in parallel.
void write_frames(const fs::path& out, const SynthConfig& config, const Scene& scene,
                  const std::vector<Pose>& poses, std::size_t begin, std::size_t end) {
  const PinholeCamera camera = config.camera();
  tbb::parallel_for(begin, end, [&](std::size_t i) {
    RgbdFrame f = render_frame(scene, camera, poses[i], config.noise, frame_seed(config.seed, i),
                               config.noise_model, config.distortion);
    apply_camera_effects(f.colour, config.camera_effects, config.seed, static_cast<double>(i) / config.fps);
    if (config.blacked_out(i)) {
      f.colour.setTo(cv::Scalar::all(0));
      f.depth.setTo(cv::Scalar::all(0));
    }
    const std::string ts = frame_timestamp(config, i);
    io::write_colour((out / "rgb" / (ts + ".png")).string(), f.colour);
    io::write_depth((out / "depth" / (ts + ".png")).string(), f.depth, config.depth_scale);
  });
}

}  // namespace

std::string frame_timestamp(const SynthConfig& config, std::size_t i) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6f", config.start_time + static_cast<double>(i) / config.fps);
  return buffer;
}

void write_sequence(const std::string& out_dir, const SynthConfig& config, const ProgressCallback& progress) {
  config.validate();
  const fs::path out(out_dir);
  io::make_folder((out / "rgb").string());
  io::make_folder((out / "depth").string());
  const SceneAndLoop scene_and_loop = make_synth_scene(config);
  const Scene& scene = scene_and_loop.scene;
  std::vector<Pose> poses = synth_trajectory(config, scene_and_loop);
  poses.resize(config.written_frames());
  const TriangleMesh mesh = scene_mesh(scene);
  io::write_ply((out / "scene_mesh.ply").string(), mesh);
  io::write_text_file((out / "camera.txt").string(), camera_line(config.camera(), config.distortion));
  io::write_text_file((out / "SOURCE.txt").string(), source_text(config, mesh));

  const std::size_t batch = 4 * static_cast<std::size_t>(std::max(1, tbb::info::default_concurrency()));
  const std::size_t total = config.written_frames();
  if (progress) progress(0, total);
  for (std::size_t begin = 0; begin < total; begin += batch) {
    const std::size_t end = std::min(total, begin + batch);
    write_frames(out, config, scene, poses, begin, end);
    if (progress) progress(end, total);
  }

  io::write_text_file((out / "rgb.txt").string(), file_list(config, "color images", "rgb"));
  io::write_text_file((out / "depth.txt").string(), file_list(config, "depth maps", "depth"));
  io::write_text_file((out / "associations.txt").string(), associations(config));
  std::vector<io::StampedPose> stamped(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i)
    stamped[i] = {std::stod(frame_timestamp(config, i)), poses[i]};
  io::write_tum_trajectory((out / "groundtruth.txt").string(), stamped);
}

}  // namespace fdslam::sim
