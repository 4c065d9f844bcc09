// The building of the bounded-memory benchmark: the camera's path keeps clear of every wall and piece of
// furniture, goes through the doors into every room and back, moves smoothly, and sees surfaces in range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/sim/building.hpp"
#include "fdslam/sim/random_scene.hpp"
#include "fdslam/sim/render.hpp"
#include "sim_test_util.hpp"

namespace fdslam::sim {
namespace {

TEST(Building, ThePathKeepsClearOfEverySurfaceAndEntersEveryRoom) {
  const BuildingConfig c;
  const Building b = make_building(1, c);
  const PathTrajectory path(b.path);
  std::printf("path %.1f m through %zu waypoints, %d objects\n", path.length(), b.path.size(),
              b.scene.object_count());
  EXPECT_GT(path.length(), 80.0);
  const int n = 4000;
  double nearest = 1e9;
  std::vector<int> visits(2 * std::size_t(c.rooms_per_side), 0);
  int previous_room = -1;
  for (int i = 0; i <= n; ++i) {
    const Vec3 p = path.pose(double(i) / n).translation();
    nearest = std::min(nearest, b.scene.distance(p));
    const double y_far = c.room_depth + c.corridor_width;
    const int row = p.y() < c.room_depth ? 0 : p.y() > y_far ? 1 : -1;
    const int room = row < 0 ? -1 : row * c.rooms_per_side + int(p.x() / c.room_width);
    if (room >= 0 && room != previous_room) ++visits[std::size_t(room)];
    previous_room = room;
  }
  EXPECT_GE(nearest, 0.3) << "closest approach to a surface (m)";
  for (std::size_t r = 0; r < visits.size(); ++r)
    EXPECT_EQ(visits[r], 2) << "room " << r << ": twice (revisit)";
}

TEST(Building, TheCameraMovesAndTurnsSmoothlyAndSeesSurfacesInRange) {
  SynthConfig config;
  config.scene = SceneKind::Building;
  const SceneAndLoop s = make_synth_scene(config);
  config.frames = 6000;
  const std::vector<Pose> poses = synth_trajectory(config, s);
  double most_step = 0.0, most_turn = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const Pose d = poses[i - 1].inverse() * poses[i];
    most_step = std::max(most_step, d.translation().norm());
    most_turn = std::max(most_turn, rotation_angle(d.linear()) * 180.0 / M_PI);
  }
  std::printf("largest step %.2f cm, largest turn %.2f deg a frame\n", 100 * most_step, most_turn);
  EXPECT_LT(most_step, 0.03);
  EXPECT_LT(most_turn, 3.0);
  const PinholeCamera camera = testing::eighth_camera();
  for (std::size_t i = 0; i < poses.size(); i += 400) {
    const RgbdFrame f = render_frame(s.scene, camera, poses[i], false, 0);
    std::size_t near = 0;
    for (int v = 0; v < f.depth.rows; ++v)
      for (int u = 0; u < f.depth.cols; ++u)
        near += f.depth.at<float>(v, u) > 0.3f && f.depth.at<float>(v, u) < 4.0f;
    // Looking along the corridor, half the image is farther.
    EXPECT_GT(double(near) / double(f.depth.total()), 0.35) << "frame " << i << ": pixels within 4 m";
  }
}

TEST(Building, TooFewFramesForThePathAreRefusedWithTheNumberNeeded) {
  SynthConfig config;
  config.scene = SceneKind::Building;
  const SceneAndLoop s = make_synth_scene(config);
  try {
    (void)synth_trajectory(config, s);  // 600 frames over > 100 m
    FAIL() << "600 frames were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--frames"), std::string::npos) << e.what();
  }
  BuildingConfig bad;
  bad.room_width = 2.0;
  EXPECT_THROW(make_building(1, bad), InputError);
}

}  // namespace
}  // namespace fdslam::sim
