#pragma once
// Random rooms for place-recognition training and evaluation: a room of random size, furniture from
// primitives along its walls and around its centre, textured or nearly textureless surfaces, and a row of
// identical shapes in different colours (repeated geometry that only colour tells apart), with a camera
// loop that keeps clear of everything. World frame: z up, metres.
#include <cstdint>
#include <string>

#include "fdslam/sim/scene.hpp"
#include "fdslam/sim/trajectory.hpp"

namespace fdslam::sim {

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

/// A scene and the camera loop that goes around its centre, clear of every surface.
struct RandomScene {
  Scene scene;
  LoopShape loop;
};

/// The same seed gives the same scene and loop (on any platform: draws come from std::mt19937_64 bits).
RandomScene make_random_scene(std::uint64_t seed, const RandomSceneConfig& config = {});

}  // namespace fdslam::sim
