#include "fdslam/app/progress.hpp"

#include <unistd.h>

#include <algorithm>

namespace fdslam::app {

ProgressBar::ProgressBar(std::string label, std::size_t total, std::FILE* out)
    : label_(std::move(label)),
      total_(std::max<std::size_t>(total, 1)),
      out_(out),
      interactive_(isatty(fileno(out)) != 0) {}

void ProgressBar::update(std::size_t done, const std::string& extra) {
  last_extra_ = extra;
  last_done_ = done;
  const double now = clock_.elapsed_ms();
  const int decile = static_cast<int>(10 * done / total_);
  if (interactive_ ? (now - last_draw_ms_ < 100.0 && done < total_) : decile == last_decile_) return;
  last_draw_ms_ = now;
  last_decile_ = decile;
  draw(done, extra);
}

void ProgressBar::finish(const std::string& extra) {
  if (finished_) return;
  finished_ = true;
  if (!interactive_ && last_decile_ == 10 && extra.empty()) return;  // the 100% line is already printed
  draw(last_done_, extra.empty() ? last_extra_ : extra);
  if (interactive_) std::fputc('\n', out_);
  std::fflush(out_);
}

void ProgressBar::draw(std::size_t done, const std::string& extra) {
  constexpr int kWidth = 30;
  const double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
  const int filled = static_cast<int>(fraction * kWidth);
  const double seconds = clock_.elapsed_ms() / 1000.0;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(out_, "%s%s [%s] %zu/%zu %3.0f%% %.1fs %s%s", interactive_ ? "\r" : "", label_.c_str(),
               bar.c_str(), done, total_, 100.0 * fraction, seconds, extra.c_str(),
               interactive_ ? "\033[K" : "\n");
  std::fflush(out_);
}

}  // namespace fdslam::app
