#include "fdslam/sim/scene_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fdslam::sim {
namespace {

constexpr double kPi = std::numbers::pi;

class MeshBuilder {
 public:
  MeshBuilder(const Scene& scene, TriangleMesh& mesh) : scene_(scene), mesh_(mesh) {}

  int vertex(const Vec3& p, const Vec3& n, int material) {
    mesh_.vertices.push_back(p.cast<float>());
    mesh_.normals.push_back(n.cast<float>());
    const Vec3f c = (scene_.shade(material, p, n) * 255.0f).cwiseMax(0.0f).cwiseMin(255.0f);
    mesh_.colours.emplace_back(static_cast<std::uint8_t>(std::lround(c.x())),
                               static_cast<std::uint8_t>(std::lround(c.y())),
                               static_cast<std::uint8_t>(std::lround(c.z())));
    return static_cast<int>(mesh_.vertices.size()) - 1;
  }
  Vec3 normal(int index) const { return mesh_.normals[index].cast<double>(); }
  /// Triangle a, b, c, wound counter-clockwise as seen from the side `front` points to.
  void triangle(int a, int b, int c, const Vec3& front) {
    const Vec3 pa = mesh_.vertices[a].cast<double>(), pb = mesh_.vertices[b].cast<double>(),
               pc = mesh_.vertices[c].cast<double>();
    if ((pb - pa).cross(pc - pa).dot(front) < 0.0) std::swap(b, c);
    mesh_.triangles.emplace_back(a, b, c);
  }
  /// A grid of quads split into triangles; `at(i, j)` gives the point and normal of grid node (i, j).
  template <class At>
  void grid(int ni, int nj, int material, At at) {
    const int base = static_cast<int>(mesh_.vertices.size());
    for (int j = 0; j <= nj; ++j)
      for (int i = 0; i <= ni; ++i) {
        const auto [p, n] = at(i, j);
        vertex(p, n, material);
      }
    auto id = [&](int i, int j) -> int { return base + j * (ni + 1) + i; };
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const Vec3 front = normal(id(i, j)) + normal(id(i + 1, j + 1));
        triangle(id(i, j), id(i + 1, j), id(i + 1, j + 1), front);
        triangle(id(i, j), id(i + 1, j + 1), id(i, j + 1), front);
      }
  }

 private:
  const Scene& scene_;
  TriangleMesh& mesh_;
};

int cells(double length, double max_edge) {
  return std::max(1, static_cast<int>(std::ceil(length / max_edge)));
}

/// Planar rectangle origin + a * eu + b * ev (a, b in [0, 1]) with unit normal n.
void add_rectangle(MeshBuilder& mb, const Vec3& origin, const Vec3& eu, const Vec3& ev, const Vec3& n,
                   int material, double max_edge) {
  const int ni = cells(eu.norm(), max_edge), nj = cells(ev.norm(), max_edge);
  mb.grid(ni, nj, material, [&](int i, int j) {
    return std::pair<Vec3, Vec3>(origin + eu * (double(i) / ni) + ev * (double(j) / nj), n);
  });
}

void add_room(MeshBuilder& mb, const Scene& scene, double max_edge) {
  const Room& r = scene.room();
  const Vec3 size = r.max - r.min;
  for (int face = 0; face < 6; ++face) {
    const int k = face / 2;
    const bool high = face % 2 == 1;
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    Vec3 origin = r.min, eu = Vec3::Zero(), ev = Vec3::Zero(), n = Vec3::Zero();
    if (high) origin[k] = r.max[k];
    eu[a] = size[a];
    ev[b] = size[b];
    n[k] = high ? -1.0 : 1.0;
    add_rectangle(mb, origin, eu, ev, n, scene.room_material(face), max_edge);
  }
}

bool on_room_boundary(const Room& room, const Vec3& face_centre, const Vec3& normal) {
  constexpr double kTouch = 1e-3;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(normal[k]) < 0.999) continue;
    if (std::abs(face_centre[k] - room.min[k]) < kTouch || std::abs(face_centre[k] - room.max[k]) < kTouch)
      return true;
  }
  return false;
}

void add_box(MeshBuilder& mb, const Scene& scene, const Placed<YawedBox>& placed, double max_edge) {
  const YawedBox& box = placed.shape;
  for (int face = 0; face < 6; ++face) {
    const int k = face / 2;
    const double sign = face % 2 == 1 ? 1.0 : -1.0;
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    Vec3 centre = Vec3::Zero(), n = Vec3::Zero(), eu = Vec3::Zero(), ev = Vec3::Zero();
    centre[k] = sign * box.half_size[k];
    n[k] = sign;
    eu[a] = 2.0 * box.half_size[a];
    ev[b] = 2.0 * box.half_size[b];
    const Vec3 world_centre = box.centre + box_world_direction(box, centre);
    const Vec3 world_n = box_world_direction(box, n);
    if (on_room_boundary(scene.room(), world_centre, world_n)) continue;
    const Vec3 world_eu = box_world_direction(box, eu), world_ev = box_world_direction(box, ev);
    add_rectangle(mb, world_centre - 0.5 * (world_eu + world_ev), world_eu, world_ev, world_n,
                  placed.material, max_edge);
  }
}

// Sphere: a latitude / longitude grid with step delta (rad). Each triangle is inscribed in the sphere, and
// its circumradius is at most half its cell's diagonal, <= r * delta / sqrt(2); the triangle's farthest point
// from the sphere is its circumcentre, at r - sqrt(r^2 - rho^2) <= r (1 - sqrt(1 - delta^2 / 2)). delta is
// chosen to make that <= max_error (0.4 mm by default, so within the 0.5 mm asked for).
void add_sphere(MeshBuilder& mb, const Placed<Sphere>& placed, double max_error) {
  const Sphere& s = placed.shape;
  const double e = std::min(max_error / s.radius, 0.5);
  const double delta = std::sqrt(2.0 * (1.0 - (1.0 - e) * (1.0 - e)));
  const int n_lat = std::max(4, static_cast<int>(std::ceil(kPi / delta)));
  const int n_lon = std::max(8, static_cast<int>(std::ceil(2.0 * kPi / delta)));
  mb.grid(n_lon, n_lat, placed.material, [&](int i, int j) {
    const double theta = kPi * j / n_lat, phi = 2.0 * kPi * i / n_lon;
    const Vec3 n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta));
    return std::pair<Vec3, Vec3>(s.centre + s.radius * n, n);
  });
}

// Cylinder: n sides of angle delta; the side quads hold straight lines of the surface, and their chords are
// at most the sagitta r (1 - cos(delta / 2)) <= max_error from the arc. The caps are flat (rings + fan),
// their rims the same chords, so the sagitta bounds the error there too.
void add_cylinder(MeshBuilder& mb, const Placed<VerticalCylinder>& placed, double max_error,
                  double max_edge) {
  const VerticalCylinder& c = placed.shape;
  const double delta = 2.0 * std::acos(std::max(0.0, 1.0 - max_error / c.radius));
  const int n = std::max(8, static_cast<int>(std::ceil(2.0 * kPi / delta)));
  const int rows = cells(c.z_max - c.z_min, max_edge);
  auto ring_point = [&](int i, double radius, double z) {
    const double phi = 2.0 * kPi * i / n;
    return Vec3(c.centre.x() + radius * std::cos(phi), c.centre.y() + radius * std::sin(phi), z);
  };
  mb.grid(n, rows, placed.material, [&](int i, int j) {
    const double phi = 2.0 * kPi * i / n;
    const double z = c.z_min + (c.z_max - c.z_min) * j / rows;
    return std::pair<Vec3, Vec3>(ring_point(i, c.radius, z), Vec3(std::cos(phi), std::sin(phi), 0.0));
  });
  const int rings = cells(c.radius, max_edge);
  for (const double z : {c.z_min, c.z_max}) {
    const Vec3 n_cap(0.0, 0.0, z == c.z_max ? 1.0 : -1.0);
    mb.grid(n, rings, placed.material, [&](int i, int j) {
      return std::pair<Vec3, Vec3>(ring_point(i, c.radius * j / rings, z), n_cap);
    });
  }
}

/// Removes triangles with a repeated vertex position (the poles and cap centres of the grids).
void drop_degenerate(TriangleMesh& mesh) {
  std::erase_if(mesh.triangles, [&](const Eigen::Vector3i& t) {
    const auto& a = mesh.vertices[t[0]];
    const auto& b = mesh.vertices[t[1]];
    const auto& c = mesh.vertices[t[2]];
    return (b - a).cross(c - a).squaredNorm() == 0.0f;
  });
}

}  // namespace

TriangleMesh scene_mesh(const Scene& scene, const SceneMeshOptions& options) {
  TriangleMesh mesh;
  MeshBuilder mb(scene, mesh);
  add_room(mb, scene, options.max_edge);
  for (const auto& b : scene.boxes()) add_box(mb, scene, b, options.max_edge);
  for (const auto& s : scene.spheres()) add_sphere(mb, s, options.max_error);
  for (const auto& c : scene.cylinders()) add_cylinder(mb, c, options.max_error, options.max_edge);
  drop_degenerate(mesh);
  return mesh;
}

}  // namespace fdslam::sim
