#include "fdslam/io/text_parse.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fdslam/core/error.hpp"
#include "fdslam/io/binary_file.hpp"

namespace fdslam::io {

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  auto is_sep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && is_sep(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_sep(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

bool is_comment_or_blank(std::string_view line) {
  for (char c : line) {
    if (c == '#') return true;
    if (c != ' ' && c != '\t' && c != '\r' && c != ',') return false;
  }
  return true;
}

bool parse_double(std::string_view field, double& out) {
  if (field.empty()) return false;
  const char* first = field.data();
  const char* last = field.data() + field.size();
  if (*first == '+') {  // from_chars rejects a leading '+', strtod accepts it
    ++first;
    if (first != last && *first == '-') return false;  // "+-5" is not a number
  }
  const auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last;
}

std::string strip_utf8_bom(std::string text) {
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  return text;
}

void for_each_data_line(const std::string& text,
                        const std::function<void(const std::string& line, std::size_t line_number)>& visit) {
  std::istringstream lines(text);
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    if (!is_comment_or_blank(line)) visit(line, line_number);
  }
}

std::string read_text_file(const std::string& path) {
  const std::vector<std::uint8_t> bytes = read_binary_file(path);
  return strip_utf8_bom(std::string(bytes.begin(), bytes.end()));
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path + ": cannot be opened for writing");
  out << text;
  if (!out) throw InputError(path + ": write error");
}

void write_text_file_atomically(const std::string& path, const std::string& text) {
  write_binary_file_atomically(path, text);
}

void make_folder(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path))
    throw InputError(path + ": cannot create output folder (" + ec.message() + ")");
}

std::string where(const std::string& path, std::size_t line_number) {
  return path + ":" + std::to_string(line_number);
}

}  // namespace fdslam::io
