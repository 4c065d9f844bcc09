#include "fdslam/app/validators.hpp"

#include <cmath>
#include <string>

#include "fdslam/io/text_parse.hpp"

namespace fdslam::app {
namespace {

/// "" when `text` is a finite number that `accept` takes, else the message.
template <class Accept>
std::string check_number(const std::string& text, Accept accept, const char* what) {
  double v = 0.0;
  if (!io::parse_double(text, v) || !std::isfinite(v) || !accept(v))
    return std::string("must be a number ") + what + ", got '" + text + "'";
  return {};
}

}  // namespace

const CLI::Validator& positive_number() {
  static const CLI::Validator v(
      [](std::string& s) {
        return check_number(
            s, [](double x) { return x > 0.0; }, "> 0");
      },
      "NUMBER > 0");
  return v;
}

const CLI::Validator& non_negative_number() {
  static const CLI::Validator v(
      [](std::string& s) {
        return check_number(
            s, [](double x) { return x >= 0.0; }, ">= 0");
      },
      "NUMBER >= 0");
  return v;
}

}  // namespace fdslam::app
