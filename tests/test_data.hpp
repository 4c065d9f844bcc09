#pragma once
// Helpers shared by the tests: where the real data sets are, and scratch folders.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include <tbb/global_control.h>

namespace fdslam::testing {

/// FDSLAM_TBB_THREADS=n limits TBB to n threads for the whole test process. For ThreadSanitizer runs
/// (DEVELOPERS.md): Debian's libtbb is not instrumented, so TBB's own hand-offs between its workers show up
/// as races; with n = 1 only our threads (the back-end's worker and the caller) run concurrently.
inline const std::unique_ptr<tbb::global_control> tbb_thread_limit = [] {
  const char* env = std::getenv("FDSLAM_TBB_THREADS");
  const int n = env ? std::atoi(env) : 0;
  return n > 0 ? std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                       static_cast<std::size_t>(n))
               : nullptr;
}();

/// Folder of the real data sets (FDSLAM_DATA_DIR, set by CMake to ../shared/data).
inline std::filesystem::path data_dir() {
  const char* env = std::getenv("FDSLAM_DATA_DIR");
  return env ? std::filesystem::path(env) : std::filesystem::path("../shared/data");
}

/// Path of a real data set, or "" when it is absent (the caller then GTEST_SKIPs with a message).
inline std::filesystem::path real_data(const std::string& name) {
  const auto p = data_dir() / name;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

#define FDSLAM_REQUIRE_DATA(var, name)                                                               \
  const auto var = ::fdslam::testing::real_data(name);                                               \
  if (var.empty())                                                                                   \
  GTEST_SKIP() << "real data set '" << name << "' not found under " << ::fdslam::testing::data_dir() \
               << " (set FDSLAM_DATA_DIR); skipping"

/// A fresh temporary folder removed when the object goes out of scope.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("fdslam_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace fdslam::testing
