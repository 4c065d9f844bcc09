#pragma once
// Runs the fdslam CLI in-process for the app tests.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fdslam/app/command.hpp"

namespace fdslam::app::testing {

struct CliResult {
  int code;
  std::string out, err;
};

/// Runs `fdslam ARGS...` and returns its exit code and what it printed.
inline CliResult run_fdslam(std::vector<std::string> args) {
  args.insert(args.begin(), "fdslam");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

/// The same, returning the exit code and storing the output where asked.
inline int cli(std::vector<std::string> args, std::string* out = nullptr, std::string* err = nullptr) {
  const CliResult r = run_fdslam(std::move(args));
  if (out) *out = r.out;
  if (err) *err = r.err;
  return r.code;
}

/// A file's whole text ("" when it cannot be read).
inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A JSON file (stats.json, --save-json outputs).
inline nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace fdslam::app::testing
