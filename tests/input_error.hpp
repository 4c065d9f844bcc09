#pragma once
// Checks of bad-input paths shared by the tests: the fdslam::InputError a statement throws, and its message.
#include <gtest/gtest.h>

#include <exception>
#include <functional>
#include <string>

#include "fdslam/core/error.hpp"

namespace fdslam::testing {

/// The message of the fdslam::InputError `f` throws; records a failure when it throws nothing or another
/// type.
inline std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const fdslam::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected fdslam::InputError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected fdslam::InputError, nothing was thrown";
  return {};
}

}  // namespace fdslam::testing

/// Expects `statement` to throw fdslam::InputError whose message contains `text`.
#define EXPECT_INPUT_ERROR(statement, text)                                                    \
  do {                                                                                         \
    const std::string fdslam_message_ = ::fdslam::testing::input_error_of([&] { statement; }); \
    EXPECT_NE(fdslam_message_.find(text), std::string::npos)                                   \
        << "message '" << fdslam_message_ << "' does not contain '" << (text) << "'";          \
  } while (0)
