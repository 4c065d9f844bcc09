#include "fdslam/io/ply.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "fdslam/core/error.hpp"
#include "fdslam/io/text_parse.hpp"

namespace fdslam::io {
namespace {

enum class Format { Ascii, BinaryLittleEndian, BinaryBigEndian };
enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type = Type::UInt8;  ///< lists only
  Type type = Type::Float32;      ///< the scalar's type, or the list items' type
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;  ///< byte offset of the body in the file
};

std::optional<Type> parse_type(std::string_view t) {
  if (t == "char" || t == "int8") return Type::Int8;
  if (t == "uchar" || t == "uint8") return Type::UInt8;
  if (t == "short" || t == "int16") return Type::Int16;
  if (t == "ushort" || t == "uint16") return Type::UInt16;
  if (t == "int" || t == "int32") return Type::Int32;
  if (t == "uint" || t == "uint32") return Type::UInt32;
  if (t == "float" || t == "float32") return Type::Float32;
  if (t == "double" || t == "float64") return Type::Float64;
  return std::nullopt;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8:
      return 1;
    case Type::Int16:
    case Type::UInt16:
      return 2;
    case Type::Int32:
    case Type::UInt32:
    case Type::Float32:
      return 4;
    case Type::Float64:
      return 8;
  }
  return 0;
}

bool is_float(Type t) {
  return t == Type::Float32 || t == Type::Float64;
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !space(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

// ---- header ----------------------------------------------------------------------------------------

class HeaderParser {
 public:
  explicit HeaderParser(const std::string& path) : path_(path) {}

  Header parse(const std::string& data) {
    std::size_t pos = 0;
    std::size_t line_number = 0;
    bool ended = false;
    while (pos < data.size() && !ended) {
      std::size_t eol = data.find('\n', pos);
      if (eol == std::string::npos) eol = data.size();
      const std::string_view line(data.data() + pos, eol - pos);
      pos = std::min(eol + 1, data.size());
      ++line_number;
      ended = parse_line(line, line_number);
    }
    if (!ended) fail("no 'end_header' line (not a PLY file, or the header is cut off)");
    if (!has_format_) fail("no 'format' line");
    header_.body_offset = pos;
    return header_;
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(path_ + ": bad PLY header: " + problem);
  }
  [[noreturn]] void fail(std::size_t line, const std::string& problem) const {
    throw InputError(where(path_, line) + ": bad PLY header: " + problem);
  }

  // Returns true at 'end_header'.
  bool parse_line(std::string_view line, std::size_t n) {
    const auto w = words(line);
    if (n == 1) {
      if (w.size() != 1 || w[0] != "ply") fail(1, "the file does not start with 'ply'");
      return false;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") return false;
    if (w[0] == "end_header") return true;
    if (w[0] == "format")
      parse_format(w, n);
    else if (w[0] == "element")
      parse_element(w, n);
    else if (w[0] == "property")
      parse_property(w, n);
    else
      fail(n, "unknown keyword '" + std::string(w[0]) + "'");
    return false;
  }

  void parse_format(const std::vector<std::string_view>& w, std::size_t n) {
    if (w.size() != 3) fail(n, "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
    if (w[2] != "1.0")
      throw InputError(where(path_, n) + ": unsupported PLY version '" + std::string(w[2]) + "'");
    if (w[1] == "ascii")
      header_.format = Format::Ascii;
    else if (w[1] == "binary_little_endian")
      header_.format = Format::BinaryLittleEndian;
    else if (w[1] == "binary_big_endian")
      header_.format = Format::BinaryBigEndian;
    else
      throw InputError(where(path_, n) + ": unsupported PLY format '" + std::string(w[1]) + "'");
    has_format_ = true;
  }

  void parse_element(const std::vector<std::string_view>& w, std::size_t n) {
    if (w.size() != 3) fail(n, "expected 'element <name> <count>'");
    Element e;
    e.name = std::string(w[1]);
    const auto [ptr, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
    if (ec != std::errc() || ptr != w[2].data() + w[2].size())
      fail(n, "element count '" + std::string(w[2]) + "' is not a non-negative integer");
    header_.elements.push_back(std::move(e));
  }

  void parse_property(const std::vector<std::string_view>& w, std::size_t n) {
    if (header_.elements.empty()) fail(n, "'property' before any 'element'");
    Property p;
    if (w.size() == 5 && w[1] == "list") {
      const auto count_type = parse_type(w[2]);
      const auto item_type = parse_type(w[3]);
      if (!count_type || !item_type) fail(n, "unknown type in list property");
      if (is_float(*count_type)) fail(n, "list count type must be an integer type");
      p = {std::string(w[4]), true, *count_type, *item_type};
    } else if (w.size() == 3) {
      const auto type = parse_type(w[1]);
      if (!type) fail(n, "unknown property type '" + std::string(w[1]) + "'");
      p = {std::string(w[2]), false, Type::UInt8, *type};
    } else {
      fail(n, "expected 'property <type> <name>' or 'property list <count type> <item type> <name>'");
    }
    header_.elements.back().properties.push_back(std::move(p));
  }

  const std::string& path_;
  Header header_;
  bool has_format_ = false;
};

// ---- body ------------------------------------------------------------------------------------------

struct Truncated {};

/// Reads the body's values one by one, as doubles (exact for every PLY integer type).
class BodyReader {
 public:
  BodyReader(const std::string& data, std::size_t offset, Format format, const std::string& path)
      : p_(data.data() + offset), end_(data.data() + data.size()), format_(format), path_(path) {}

  double read(Type t) { return format_ == Format::Ascii ? read_ascii() : read_binary(t); }
  /// Bytes left (binary) or characters left (ascii).
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  double read_ascii() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\n')) ++p_;
    if (p_ == end_) throw Truncated{};
    const char* start = p_;
    while (p_ < end_ && !(*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\n')) ++p_;
    double value = 0.0;
    const char* first = (*start == '+') ? start + 1 : start;
    const auto [ptr, ec] = std::from_chars(first, p_, value);
    if (ec != std::errc() || ptr != p_)
      throw InputError(path_ + ": malformed PLY body: '" + std::string(start, p_) + "' is not a number");
    return value;
  }

  template <class T>
  T take() {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, p_, sizeof(T));
    p_ += sizeof(T);
    const bool file_little = format_ == Format::BinaryLittleEndian;
    if (file_little != (std::endian::native == std::endian::little)) std::reverse(bytes, bytes + sizeof(T));
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }

  double read_binary(Type t) {
    if (remaining() < type_size(t)) throw Truncated{};
    switch (t) {
      case Type::Int8:
        return take<std::int8_t>();
      case Type::UInt8:
        return take<std::uint8_t>();
      case Type::Int16:
        return take<std::int16_t>();
      case Type::UInt16:
        return take<std::uint16_t>();
      case Type::Int32:
        return take<std::int32_t>();
      case Type::UInt32:
        return take<std::uint32_t>();
      case Type::Float32:
        return take<float>();
      case Type::Float64:
        return take<double>();
    }
    return 0.0;
  }

  const char* p_;
  const char* end_;
  Format format_;
  const std::string& path_;
};

/// Role of a vertex property in the mesh.
enum Role { X, Y, Z, Red, Green, Blue, Nx, Ny, Nz, Ignored };

Role vertex_role(const Property& p) {
  if (p.is_list) return Ignored;
  static constexpr const char* names[] = {"x", "y", "z", "red", "green", "blue", "nx", "ny", "nz"};
  for (int i = 0; i < 9; ++i)
    if (p.name == names[i]) return static_cast<Role>(i);
  if (p.name == "r" || p.name == "diffuse_red") return Red;
  if (p.name == "g" || p.name == "diffuse_green") return Green;
  if (p.name == "b" || p.name == "diffuse_blue") return Blue;
  return Ignored;
}

std::uint8_t to_colour(double v, Type t) {
  const double scaled = is_float(t) ? v * 255.0 : v;
  return static_cast<std::uint8_t>(std::clamp(std::round(scaled), 0.0, 255.0));
}

class BodyParser {
 public:
  BodyParser(const Header& header, const std::string& data, const std::string& path)
      : header_(header), in_(data, header.body_offset, header.format, path), path_(path) {}

  TriangleMesh parse() {
    for (const Element& e : header_.elements) {
      if (e.name == "vertex")
        read_vertices(e);
      else if (e.name == "face")
        read_faces(e);
      else
        skip_element(e);
    }
    check_faces();
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void truncated(const Element& e, std::size_t i) const {
    throw InputError(path_ + ": truncated PLY body: the file ends in element '" + e.name + "' item " +
                     std::to_string(i) + " of " + std::to_string(e.count));
  }

  /// Reserves at most what the remaining bytes can hold, so a corrupt count cannot exhaust memory.
  std::size_t plausible(std::size_t count) const { return std::min(count, in_.remaining() + 1); }

  void skip_list(const Property& p) {
    const double n = in_.read(p.count_type);
    if (n < 0.0) throw InputError(path_ + ": malformed PLY body: negative list length");
    for (double i = 0; i < n; ++i) in_.read(p.type);
  }

  void read_vertices(const Element& e) {
    std::vector<Role> roles;
    bool has[9] = {};
    for (const Property& p : e.properties) {
      roles.push_back(vertex_role(p));
      if (roles.back() != Ignored) has[roles.back()] = true;
    }
    if (!has[X] || !has[Y] || !has[Z])
      throw InputError(path_ + ": bad PLY header: element 'vertex' lacks x, y or z");
    const bool colours = has[Red] && has[Green] && has[Blue];
    const bool normals = has[Nx] && has[Ny] && has[Nz];
    mesh_.vertices.reserve(plausible(e.count));
    for (std::size_t i = 0; i < e.count; ++i) {
      try {
        read_vertex(e, roles, colours, normals);
      } catch (const Truncated&) {
        truncated(e, i);
      }
    }
  }

  void read_vertex(const Element& e, const std::vector<Role>& roles, bool colours, bool normals) {
    Eigen::Vector3f v = Eigen::Vector3f::Zero(), n = Eigen::Vector3f::Zero();
    TriangleMesh::Colour c = TriangleMesh::Colour::Zero();
    for (std::size_t k = 0; k < roles.size(); ++k) {
      const Property& p = e.properties[k];
      if (p.is_list) {
        skip_list(p);
        continue;
      }
      const double value = in_.read(p.type);
      const Role r = roles[k];
      if (r <= Z)
        v[r] = static_cast<float>(value);
      else if (r <= Blue)
        c[r - Red] = to_colour(value, p.type);
      else if (r <= Nz)
        n[r - Nx] = static_cast<float>(value);
    }
    if (!v.allFinite())
      throw InputError(path_ + ": vertex " + std::to_string(mesh_.vertices.size()) +
                       " is not finite (NaN or infinite coordinates)");
    mesh_.vertices.push_back(v);
    if (colours) mesh_.colours.push_back(c);
    if (normals) mesh_.normals.push_back(n);
  }

  void read_faces(const Element& e) {
    mesh_.triangles.reserve(plausible(e.count));
    for (std::size_t i = 0; i < e.count; ++i) {
      try {
        for (const Property& p : e.properties) {
          if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
            read_polygon(p);
          else if (p.is_list)
            skip_list(p);
          else
            in_.read(p.type);
        }
      } catch (const Truncated&) {
        truncated(e, i);
      }
    }
  }

  void read_polygon(const Property& p) {
    const double n = in_.read(p.count_type);
    if (n < 0.0) throw InputError(path_ + ": malformed PLY body: negative polygon size");
    polygon_.clear();
    for (double k = 0; k < n; ++k) {
      const double index = in_.read(p.type);
      if (index != std::floor(index))
        throw InputError(path_ + ": malformed PLY body: non-integer face index");
      polygon_.push_back(static_cast<std::int64_t>(index));
    }
    for (std::size_t k = 2; k < polygon_.size(); ++k)  // triangle fan; polygons under 3 corners are ignored
      faces_.push_back({polygon_[0], polygon_[k - 1], polygon_[k]});
  }

  void skip_element(const Element& e) {
    for (std::size_t i = 0; i < e.count; ++i) {
      try {
        for (const Property& p : e.properties) {
          if (p.is_list)
            skip_list(p);
          else
            in_.read(p.type);
        }
      } catch (const Truncated&) {
        truncated(e, i);
      }
    }
  }

  void check_faces() {
    const auto n = static_cast<std::int64_t>(mesh_.vertices.size());
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      for (std::int64_t index : faces_[f]) {
        if (index < 0 || index >= n)
          throw InputError(path_ + ": face index " + std::to_string(index) + " out of range (the file has " +
                           std::to_string(n) + " vertices)");
      }
      mesh_.triangles.emplace_back(static_cast<int>(faces_[f][0]), static_cast<int>(faces_[f][1]),
                                   static_cast<int>(faces_[f][2]));
    }
  }

  const Header& header_;
  BodyReader in_;
  const std::string& path_;
  TriangleMesh mesh_;
  std::vector<std::int64_t> polygon_;
  std::vector<std::array<std::int64_t, 3>> faces_;
};

// ---- writing ---------------------------------------------------------------------------------------

template <class T>
void append_le(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

void check_mesh(const std::string& path, const TriangleMesh& mesh) {
  const std::size_t n = mesh.vertices.size();
  if (mesh.has_colours() && mesh.colours.size() != n)
    throw InputError(path + ": cannot write PLY: " + std::to_string(mesh.colours.size()) + " colours for " +
                     std::to_string(n) + " vertices");
  if (mesh.has_normals() && mesh.normals.size() != n)
    throw InputError(path + ": cannot write PLY: " + std::to_string(mesh.normals.size()) + " normals for " +
                     std::to_string(n) + " vertices");
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= n)
        throw InputError(path + ": cannot write PLY: triangle index " + std::to_string(t[k]) +
                         " out of range (" + std::to_string(n) + " vertices)");
}

std::string ply_header(const TriangleMesh& mesh) {
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment written by fdslam\n";
  h << "element vertex " << mesh.vertices.size() << "\n";
  h << "property float x\nproperty float y\nproperty float z\n";
  if (mesh.has_colours()) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (mesh.has_normals()) h << "property float nx\nproperty float ny\nproperty float nz\n";
  if (!mesh.is_point_cloud())
    h << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\n";
  h << "end_header\n";
  return h.str();
}

std::string ply_body(const TriangleMesh& mesh) {
  std::string out;
  const std::size_t vertex_size = 12 + (mesh.has_colours() ? 3 : 0) + (mesh.has_normals() ? 12 : 0);
  out.reserve(mesh.vertices.size() * vertex_size + mesh.triangles.size() * 13);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) append_le<float>(out, mesh.vertices[i][k]);
    if (mesh.has_colours())
      for (int k = 0; k < 3; ++k) append_le<std::uint8_t>(out, mesh.colours[i][k]);
    if (mesh.has_normals())
      for (int k = 0; k < 3; ++k) append_le<float>(out, mesh.normals[i][k]);
  }
  for (const auto& t : mesh.triangles) {
    append_le<std::uint8_t>(out, 3);
    for (int k = 0; k < 3; ++k) append_le<std::int32_t>(out, t[k]);
  }
  return out;
}

std::string read_binary_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": PLY file not found or not readable");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return buffer.str();
}

}  // namespace

void write_ply(const std::string& path, const TriangleMesh& mesh) {
  check_mesh(path, mesh);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path + ": cannot be opened for writing");
  const std::string header = ply_header(mesh);
  const std::string body = ply_body(mesh);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
  if (!out) throw InputError(path + ": write error");
}

TriangleMesh read_ply(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": PLY file not found");
  const std::string data = read_binary_file(path);
  const Header header = HeaderParser(path).parse(data);
  return BodyParser(header, data, path).parse();
}

}  // namespace fdslam::io
