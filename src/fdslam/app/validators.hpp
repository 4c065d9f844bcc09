#pragma once
// Option checks with plain messages (CLI11 2.1's PositiveNumber prints its range as a 300-digit double).
#include <CLI/CLI.hpp>

namespace fdslam::app {

/// A number > 0: "must be a number > 0, got '0'".
const CLI::Validator& positive_number();
/// A number >= 0.
const CLI::Validator& non_negative_number();

}  // namespace fdslam::app
