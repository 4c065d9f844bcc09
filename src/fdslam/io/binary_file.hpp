#pragma once
// Whole binary files in and out (saved maps).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace fdslam::io {

/// The bytes of a file; throws InputError naming it when it is missing, a folder or unreadable.
std::vector<std::uint8_t> read_binary_file(const std::string& path);
/// Writes `bytes` to `path` through `path`.tmp and a rename (a reader, or a process killed mid-write, never
/// sees half a file); throws InputError naming the file when it cannot be written.
void write_binary_file_atomically(const std::string& path, std::string_view bytes);
void write_binary_file_atomically(const std::string& path, const std::vector<std::uint8_t>& bytes);

}  // namespace fdslam::io
