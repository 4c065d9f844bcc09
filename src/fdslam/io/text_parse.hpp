#pragma once
// Small, strict helpers for the line-oriented text files of RGB-D data sets.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace fdslam::io {

/// Splits a line into fields separated by spaces, tabs or commas (as TUM's scripts do).
std::vector<std::string_view> split_fields(std::string_view line);
/// True for a line that is empty, blank or a '#' comment.
bool is_comment_or_blank(std::string_view line);
/// Parses a whole field as a double (no trailing characters). Returns false when it is not a number.
bool parse_double(std::string_view field, double& out);
/// Calls `visit(line, line_number)` (numbers from 1) for each line that is not blank or a '#' comment.
void for_each_data_line(const std::string& text,
                        const std::function<void(const std::string& line, std::size_t line_number)>& visit);
/// Reads a whole text file; throws InputError naming the file when it is missing or unreadable.
std::string read_text_file(const std::string& path);
/// `text` without a leading UTF-8 byte-order mark (editors on Windows write one); read_text_file strips it.
std::string strip_utf8_bom(std::string text);
/// Writes `text` to a file, replacing it; throws InputError naming the file when it cannot be written.
void write_text_file(const std::string& path, const std::string& text);
/// The same through `path`.tmp and a rename, so that a reader, or a process killed mid-write, never sees
/// half a file.
void write_text_file_atomically(const std::string& path, const std::string& text);
/// Creates a folder and its parents where missing; throws InputError naming it when that fails.
void make_folder(const std::string& path);
/// "path:line" for messages.
std::string where(const std::string& path, std::size_t line_number);

}  // namespace fdslam::io
