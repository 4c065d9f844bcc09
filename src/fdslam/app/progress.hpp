#pragma once
#include <cstddef>
#include <cstdio>
#include <string>

#include "fdslam/core/timer.hpp"

namespace fdslam::app {

/// A progress bar on stderr: redrawn in place on a terminal, a line every 10% otherwise (logs, CI).
/// Not thread-safe: call update() from one thread.
class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total, std::FILE* out = stderr);
  /// `done` items of `total`; `extra` is shown after the counts (e.g. "31.2 fps").
  void update(std::size_t done, const std::string& extra = "");
  /// Ends the bar's line at the last update's count (a run cut short shows where it stopped); without
  /// `extra`, the last update's stays.
  void finish(const std::string& extra = "");

 private:
  void draw(std::size_t done, const std::string& extra);
  std::string label_;
  std::string last_extra_;
  std::size_t last_done_ = 0;
  std::size_t total_;
  std::FILE* out_;
  bool interactive_;
  int last_decile_ = -1;
  double last_draw_ms_ = -1e9;
  Stopwatch clock_;
  bool finished_ = false;
};

}  // namespace fdslam::app
