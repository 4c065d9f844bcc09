#pragma once
// Configuration of the synthetic RGB-D sequence.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "fdslam/core/camera.hpp"
#include "fdslam/sim/camera_effects.hpp"
#include "fdslam/sim/noise_model.hpp"

namespace fdslam::sim {

enum class SceneKind {
  Default,   ///< the fixed 6 x 5 x 3 m room (make_default_scene)
  Random,    ///< a random room drawn from the seed (make_random_scene)
  Building,  ///< rooms on both sides of a corridor, visited twice (make_building)
};
std::string to_string(SceneKind kind);
/// "default", "random", "building"; throws InputError otherwise.
SceneKind parse_scene_kind(const std::string& name);

/// How the surfaces are painted.
enum class Texturing {
  Textured,     ///< value noise with stripes and blobs, as the default scene
  Textureless,  ///< one colour per surface, with noise of at most 3 % contrast
  Mixed,        ///< each surface one or the other, half and half
};
std::string to_string(Texturing t);
/// "textured", "textureless", "mixed"; throws InputError otherwise.
Texturing parse_texturing(const std::string& name);

struct RandomSceneConfig {
  double min_extent = 5.0;  ///< m; the room's x and y extents are drawn in [min_extent, max_extent]
  double max_extent = 8.0;
  double min_height = 2.5;  ///< m; ceiling height in [min_height, max_height]
  double max_height = 3.2;
  int min_wall_objects = 4;  ///< boxes and cylinders along the walls, drawn in [min, max]
  int max_wall_objects = 10;
  double wall_band = 0.8;    ///< m; furniture along the walls stays within this of them
  double clearance = 0.6;    ///< m; the camera loop keeps at least this from every surface
  bool repeated_row = true;  ///< a row of 3-4 identical boxes along one wall, each in its own colour
  Texturing texturing = Texturing::Mixed;

  /// Throws InputError naming `what` and the field for values that cannot make a room.
  void validate(const std::string& what) const;
};

/// The building (sim/building.hpp): two rows of rooms along a corridor.
struct BuildingConfig {
  int rooms_per_side = 2;        ///< rooms along each side of the corridor
  double room_width = 5.0;       ///< m, along the corridor
  double room_depth = 4.0;       ///< m, away from the corridor
  double corridor_width = 2.4;   ///< m
  double height = 2.8;           ///< m, floor to ceiling
  double door_width = 1.4;       ///< m
  double wall_thickness = 0.12;  ///< m
  bool revisit = true;           ///< a second pass through the rooms in reverse order
  double max_step = 0.03;        ///< m; more camera travel per frame than this is refused (tracking fails)
  /// Every room furnished and painted alike (the rows mirrored): places that look the same but are other
  /// rooms, for loop and relocalisation decisions (perceptual aliasing).
  bool identical_rooms = false;

  /// Throws InputError naming `what` and the field for values that cannot make the building.
  void validate(const std::string& what) const;
};

struct SynthConfig {
  SceneKind scene = SceneKind::Default;
  RandomSceneConfig random;  ///< the random room's settings (scene: random)
  BuildingConfig building;   ///< the building's settings (scene: building)
  std::size_t frames = 600;  ///< frames over the whole (closed) loop or the building's path
  /// Write only the first this-many frames of the loop (0 = all): a short sequence at the full loop's speed,
  /// for tests and quick looks.
  std::size_t first_frames = 0;
  std::size_t written_frames() const {
    return first_frames > 0 && first_frames < frames ? first_frames : frames;
  }
  /// Frames [blackout_begin, blackout_end) are written black with no depth (a covered lens) while the
  /// camera moves on along the loop: a kidnapped camera with exact ground truth. Equal: none.
  std::size_t blackout_begin = 0;
  std::size_t blackout_end = 0;
  bool blacked_out(std::size_t i) const { return i >= blackout_begin && i < blackout_end; }
  int width = 640;  ///< image size (px)
  int height = 480;
  /// fx, fy, cx, cy (its width / height are ignored). Unset: 525 / 525 / 319.5 / 239.5 at 640 x 480, and
  /// for other sizes the same field of view: fx = fy = 525 * width / 640, cx = (width - 1) / 2,
  /// cy = (height - 1) / 2.
  std::optional<PinholeCamera> intrinsics;
  /// Lens distortion of the rendered images (colour and the depth registered to it); camera.txt then holds
  /// it after the intrinsics, and the reader removes it on load.
  Distortion distortion;
  /// Exposure and white-balance drift and vignetting of the colour images (CameraEffects; none by default).
  CameraEffects camera_effects;
  bool noise = true;            ///< sensor noise (NoiseModel) on depth and colour
  std::uint64_t seed = 1;       ///< texture and noise seed
  double fps = 30.0;            ///< frame rate (Hz)
  double start_time = 1.0;      ///< timestamp of the first frame (s)
  double depth_scale = 5000.0;  ///< depth PNG units per metre (TUM)
  NoiseModel noise_model;

  /// The camera of the rendered images.
  PinholeCamera camera() const;
  /// Throws InputError for values that cannot make a sequence (no frames, empty image, bad intrinsics,
  /// non-positive fps or depth scale).
  void validate() const;
};

}  // namespace fdslam::sim
