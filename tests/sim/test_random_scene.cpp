#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fdslam/core/error.hpp"
#include "fdslam/sim/random_scene.hpp"
#include "fdslam/sim/render.hpp"
#include "sim_test_util.hpp"

namespace fdslam::sim {
namespace {

/// Floor-plan circle of an object standing on the floor (the centre's table top items are not).
struct Circle {
  Vec2 centre;
  double radius;
};
std::vector<Circle> floor_objects(const Scene& s) {
  std::vector<Circle> out;
  for (const auto& b : s.boxes())
    if (std::abs(b.shape.centre.z() - b.shape.half_size.z()) < 1e-9)
      out.push_back({b.shape.centre.head<2>(), b.shape.half_size.head<2>().norm()});
  for (const auto& c : s.cylinders())
    if (c.shape.z_min == 0.0) out.push_back({c.shape.centre, c.shape.radius});
  return out;
}

TEST(RandomScene, TheLoopKeepsClearOfEverySurfaceAndObjectsDoNotOverlap) {
  const RandomSceneConfig config;
  for (const Texturing t : {Texturing::Textured, Texturing::Textureless, Texturing::Mixed})
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      RandomSceneConfig c = config;
      c.texturing = t;
      const SceneAndLoop r = make_random_scene(seed, c);
      const LoopTrajectory loop(r.loop);
      double nearest = 1e9;
      for (int i = 0; i <= 400; ++i) nearest = std::min(nearest, r.scene.distance(loop.position(i / 400.0)));
      EXPECT_GE(nearest, c.clearance) << "seed " << seed << ", " << to_string(t);
      const auto objects = floor_objects(r.scene);
      EXPECT_GE(objects.size(), 4u) << "seed " << seed;
      for (std::size_t i = 0; i < objects.size(); ++i) {
        const Room& room = r.scene.room();
        EXPECT_TRUE((objects[i].centre.array() > room.min.head<2>().array()).all() &&
                    (objects[i].centre.array() < room.max.head<2>().array()).all());
        for (std::size_t j = 0; j < i; ++j)
          EXPECT_GE((objects[i].centre - objects[j].centre).norm(),
                    objects[i].radius + objects[j].radius - 1e-9)
              << "seed " << seed << ": objects " << i << " and " << j << " overlap";
      }
    }
}

TEST(RandomScene, TheLoopSeesTheRoomFromEveryPose) {
  const SceneAndLoop r = make_random_scene(3);
  const LoopTrajectory loop(r.loop);
  const PinholeCamera camera = testing::eighth_camera();
  for (int i = 0; i < 10; ++i) {
    const RgbdFrame f = render_frame(r.scene, camera, loop.pose(i / 10.0), false, 0);
    EXPECT_EQ(count_valid_depth(f.depth), f.depth.total()) << "pose " << i;  // inside a closed room
  }
}

TEST(RandomScene, SeedsAreRepeatableAndDiffer) {
  const SceneAndLoop a = make_random_scene(7), b = make_random_scene(7), c = make_random_scene(8);
  ASSERT_EQ(a.scene.boxes().size(), b.scene.boxes().size());
  for (std::size_t i = 0; i < a.scene.boxes().size(); ++i)
    EXPECT_EQ(a.scene.boxes()[i].shape.centre, b.scene.boxes()[i].shape.centre);
  EXPECT_EQ(a.scene.room().max, b.scene.room().max);
  EXPECT_NE(a.scene.room().max, c.scene.room().max);
  // The texturing changes the paint only: textured and textureless versions of a seed share the layout.
  RandomSceneConfig plain;
  plain.texturing = Texturing::Textureless;
  const SceneAndLoop p = make_random_scene(7, plain);
  ASSERT_EQ(p.scene.boxes().size(), a.scene.boxes().size());
  ASSERT_EQ(p.scene.cylinders().size(), a.scene.cylinders().size());
  for (std::size_t i = 0; i < a.scene.boxes().size(); ++i)
    EXPECT_EQ(p.scene.boxes()[i].shape.half_size, a.scene.boxes()[i].shape.half_size);
  EXPECT_EQ(p.loop.semi_axes, a.loop.semi_axes);
}

/// Largest relative spread of a material's albedo over a 2 m cube of sample points.
double contrast(const Material& m) {
  float lo = 1e9f, hi = 0.0f;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(0.01 * (i % 20), 0.013 * (i / 20 % 10), 0.2 * (i / 200));
    const float v = albedo(m, p).sum();
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return (hi - lo) / hi;
}

TEST(RandomScene, TexturelessSurfacesHaveAlmostNoContrast) {
  RandomSceneConfig c;
  c.texturing = Texturing::Textureless;
  const SceneAndLoop plain = make_random_scene(5, c);
  for (const Material& m : plain.scene.materials()) EXPECT_LT(contrast(m), 0.035);
  c.texturing = Texturing::Textured;
  const SceneAndLoop rich = make_random_scene(5, c);
  const auto& textured = rich.scene.materials();
  const auto strong =
      std::count_if(textured.begin(), textured.end(), [](const Material& m) { return contrast(m) > 0.2; });
  EXPECT_GT(strong, long(textured.size() / 2));
}

TEST(RandomScene, ARowOfIdenticalBoxesInDifferentColours) {
  const SceneAndLoop r = make_random_scene(11);
  std::size_t best = 0;
  for (const auto& a : r.scene.boxes()) {
    std::vector<Vec3f> colours;
    for (const auto& b : r.scene.boxes())
      if (b.shape.half_size == a.shape.half_size) colours.push_back(r.scene.materials()[b.material].colour_a);
    if (colours.size() <= best) continue;
    best = colours.size();
    for (std::size_t i = 1; i < colours.size(); ++i) EXPECT_NE(colours[i], colours[0]);
  }
  EXPECT_GE(best, 3u);
  RandomSceneConfig none;
  none.repeated_row = false;
  std::size_t repeated = 0;
  const SceneAndLoop plain = make_random_scene(11, none);
  for (std::size_t i = 0; i < plain.scene.boxes().size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      repeated += plain.scene.boxes()[i].shape.half_size == plain.scene.boxes()[j].shape.half_size;
  EXPECT_EQ(repeated, 0u);
}

TEST(RandomScene, RejectsConfigsThatLeaveNoRoom) {
  RandomSceneConfig c;
  c.min_extent = 3.0;
  EXPECT_THROW(make_random_scene(1, c), InputError);
  c = RandomSceneConfig{};
  c.max_extent = 4.0;
  EXPECT_THROW(c.validate("c"), InputError);
  EXPECT_THROW(parse_texturing("shiny"), InputError);
  EXPECT_EQ(parse_texturing("textureless"), Texturing::Textureless);
}

}  // namespace
}  // namespace fdslam::sim
