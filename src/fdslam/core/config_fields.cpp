#include "fdslam/core/config_fields.hpp"

#include <cmath>
#include <cstdio>

namespace fdslam {

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", v);
  return text;
}

}  // namespace

bool Bound::admits_number(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above_low = lo_open_ ? v > lo_ : v >= lo_;
  const bool below_high = hi_open_ ? v < hi_ : v <= hi_;
  return above_low && below_high;
}

std::string Bound::words() const {
  const bool low = std::isfinite(lo_), high = std::isfinite(hi_);
  if (!low && !high) return "must be finite";
  if (!high) {
    if (lo_ == 0.0) return lo_open_ ? "must be positive" : "must be >= 0";
    return lo_open_ ? "must be > " + number(lo_) : "must be at least " + number(lo_);
  }
  if (!low) return hi_open_ ? "must be < " + number(hi_) : "must be at most " + number(hi_);
  return std::string("must be in ") + (lo_open_ ? "(" : "[") + number(lo_) + ", " + number(hi_) +
         (hi_open_ ? ")" : "]");
}

std::string value_text(double v) {
  return number(v);
}

std::string value_text(long long v) {
  return std::to_string(v);
}

std::string value_text(unsigned long long v) {
  return std::to_string(v);
}

}  // namespace fdslam
