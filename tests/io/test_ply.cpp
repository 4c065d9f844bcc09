#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>

#include "fdslam/core/error.hpp"
#include "fdslam/io/ply.hpp"
#include "test_data.hpp"

namespace fdslam::io {
namespace {

using fdslam::testing::TempDir;

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

TriangleMesh tetrahedron(bool colours, bool normals) {
  TriangleMesh m;
  m.vertices = {{0.f, 0.f, 0.f}, {1.5f, 0.f, 0.f}, {0.f, -2.25f, 0.f}, {0.f, 0.f, 3.125f}};
  if (colours) m.colours = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {10, 20, 30}};
  if (normals) m.normals = {{0.f, 0.f, 1.f}, {1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, {0.6f, 0.8f, 0.f}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

void expect_equal(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.colours.size(), b.colours.size());
  ASSERT_EQ(a.normals.size(), b.normals.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) EXPECT_EQ(a.vertices[i], b.vertices[i]);
  for (std::size_t i = 0; i < a.colours.size(); ++i) EXPECT_EQ(a.colours[i], b.colours[i]);
  for (std::size_t i = 0; i < a.normals.size(); ++i) EXPECT_EQ(a.normals[i], b.normals[i]);
  for (std::size_t i = 0; i < a.triangles.size(); ++i) EXPECT_EQ(a.triangles[i], b.triangles[i]);
}

void expect_input_error(const std::string& path, const std::string& fragment) {
  try {
    read_ply(path);
    ADD_FAILURE() << "expected InputError for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(Ply, BinaryRoundTripWithColoursAndNormals) {
  TempDir dir;
  const TriangleMesh m = tetrahedron(true, true);
  write_ply(dir / "m.ply", m);
  expect_equal(m, read_ply(dir / "m.ply"));
}

TEST(Ply, BinaryRoundTripPlainMeshAndPointCloud) {
  TempDir dir;
  const TriangleMesh m = tetrahedron(false, false);
  write_ply(dir / "m.ply", m);
  expect_equal(m, read_ply(dir / "m.ply"));

  TriangleMesh cloud = tetrahedron(true, false);
  cloud.triangles.clear();
  write_ply(dir / "c.ply", cloud);
  const TriangleMesh back = read_ply(dir / "c.ply");
  expect_equal(cloud, back);
  EXPECT_TRUE(back.is_point_cloud());
}

TEST(Ply, WrittenHeaderIsBinaryLittleEndian) {
  TempDir dir;
  write_ply(dir / "m.ply", tetrahedron(true, true));
  std::ifstream in(dir / "m.ply", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_NE(text.find("property uchar red"), std::string::npos);
  EXPECT_NE(text.find("property float nx"), std::string::npos);
  EXPECT_NE(text.find("element face 4\nproperty list uchar int vertex_indices\nend_header\n"),
            std::string::npos);
}

TEST(Ply, ReadsHandWrittenAsciiWithExtraPropertiesAndQuads) {
  TempDir dir;
  write_text(dir / "a.ply",
             "ply\r\n"
             "format ascii 1.0\r\n"
             "comment hand written\n"
             "obj_info nothing\n"
             "element vertex 4\n"
             "property double x\n"
             "property double y\n"
             "property double z\n"
             "property float confidence\n"
             "property list uchar short junk\n"
             "property uchar red\n"
             "property uchar green\n"
             "property uchar blue\n"
             "element material 1\n"
             "property list int float values\n"
             "element face 2\n"
             "property uchar flags\n"
             "property list uchar uint vertex_indices\n"
             "end_header\n"
             "0 0 0 0.5 2 7 8 1 2 3\n"
             "1 0 0 0.5 0 4 5 6\n"
             "1 1 0 0.5 1 -3 7 8 9\n"
             "0 1 0.25 0.5 0 10 11 12\n"
             "3 1.0 2.0 3.0\n"
             "9 4 0 1 2 3\n"
             "0 3 0 2 3\n");
  const TriangleMesh m = read_ply(dir / "a.ply");
  ASSERT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.vertices[3], Eigen::Vector3f(0.f, 1.f, 0.25f));
  ASSERT_EQ(m.colours.size(), 4u);
  EXPECT_EQ(m.colours[0], TriangleMesh::Colour(1, 2, 3));
  EXPECT_EQ(m.colours[2], TriangleMesh::Colour(7, 8, 9));
  EXPECT_TRUE(m.normals.empty());
  ASSERT_EQ(m.triangles.size(), 3u);  // the quad becomes a fan of two
  EXPECT_EQ(m.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(m.triangles[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_EQ(m.triangles[2], Eigen::Vector3i(0, 2, 3));
}

TEST(Ply, ReadsBinaryBigEndianWithFloatColours) {
  TempDir dir;
  std::string data =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float red\nproperty float green\nproperty float blue\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto put_be = [&](const auto value) {
    unsigned char b[sizeof(value)];
    std::memcpy(b, &value, sizeof(value));
    for (std::size_t i = sizeof(value); i-- > 0;) data.push_back(static_cast<char>(b[i]));
  };
  for (int i = 0; i < 3; ++i) {
    put_be(static_cast<float>(i));
    put_be(2.0f * i);
    put_be(-1.0f);
    put_be(1.0f);
    put_be(0.0f);
    put_be(0.5f);
  }
  data.push_back(3);
  for (int i : {2, 1, 0}) put_be(static_cast<std::int32_t>(i));
  write_text(dir / "be.ply", data);
  const TriangleMesh m = read_ply(dir / "be.ply");
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.vertices[2], Eigen::Vector3f(2.f, 4.f, -1.f));
  EXPECT_EQ(m.colours[1], TriangleMesh::Colour(255, 0, 128));
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.triangles[0], Eigen::Vector3i(2, 1, 0));
}

TEST(Ply, MissingFile) {
  TempDir dir;
  expect_input_error(dir / "none.ply", "not found");
}

TEST(Ply, NonFiniteVertexIsAnErrorNamingItsIndex) {
  TempDir dir;
  write_text(dir / "nan.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "end_header\n0 0 0\n1 1 1\n1 nan 2\n");
  expect_input_error(dir / "nan.ply", "vertex 2 is not finite");
}

TEST(Ply, BadHeaders) {
  TempDir dir;
  write_text(dir / "a.ply", "plx\nformat ascii 1.0\nend_header\n");
  expect_input_error(dir / "a.ply", "bad PLY header");
  write_text(dir / "b.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n");
  expect_input_error(dir / "b.ply", "end_header");
  write_text(dir / "c.ply",
             "ply\nformat ascii 1.0\nelement vertex 1\nproperty quaternion x\nend_header\n0\n");
  expect_input_error(dir / "c.ply", "unknown property type");
  write_text(dir / "d.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n");
  expect_input_error(dir / "d.ply", "lacks x, y or z");
  write_text(dir / "e.ply", "ply\nformat ascii 1.0\nelement vertex many\nend_header\n");
  expect_input_error(dir / "e.ply", "element count");
  write_text(dir / "f.ply", "ply\nproperty float x\nend_header\n");
  expect_input_error(dir / "f.ply", "before any 'element'");
  write_text(dir / "g.ply", "");
  expect_input_error(dir / "g.ply", "bad PLY header");
}

TEST(Ply, UnsupportedFormat) {
  TempDir dir;
  write_text(dir / "a.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n");
  expect_input_error(dir / "a.ply", "unsupported PLY format");
  write_text(dir / "b.ply", "ply\nformat ascii 2.0\nend_header\n");
  expect_input_error(dir / "b.ply", "unsupported PLY version");
}

TEST(Ply, TruncatedBody) {
  TempDir dir;
  write_ply(dir / "m.ply", tetrahedron(true, true));
  std::ifstream in(dir / "m.ply", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t cut : {std::size_t{5}, std::size_t{40}, std::size_t{90}}) {
    write_text(dir / "t.ply", text.substr(0, text.size() - cut));
    expect_input_error(dir / "t.ply", "truncated");
  }
  write_text(dir / "a.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "end_header\n0 0 0\n1 1 1\n2 2\n");
  expect_input_error(dir / "a.ply", "truncated");
  write_text(dir / "b.ply",
             "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
             "end_header\n0 zero 0\n");
  expect_input_error(dir / "b.ply", "not a number");
}

TEST(Ply, FaceIndexOutOfRange) {
  TempDir dir;
  write_text(dir / "a.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
             "3 0 1 3\n");
  expect_input_error(dir / "a.ply", "out of range");
  write_text(dir / "b.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
             "3 0 -1 2\n");
  expect_input_error(dir / "b.ply", "out of range");
}

TEST(Ply, WriteRejectsBadMeshAndUnwritablePath) {
  TempDir dir;
  TriangleMesh m = tetrahedron(true, false);
  m.colours.pop_back();
  EXPECT_THROW(write_ply(dir / "m.ply", m), InputError);
  m = tetrahedron(false, false);
  m.triangles.push_back({0, 1, 4});
  EXPECT_THROW(write_ply(dir / "m.ply", m), InputError);
  EXPECT_THROW(write_ply(dir / "no/such/folder/m.ply", tetrahedron(false, false)), InputError);
}

}  // namespace
}  // namespace fdslam::io
