#pragma once
// Data paths for the I/O tests. They use testutil.hpp's environment variables when set and
// otherwise fall back to paths derived from this header's own location (tests/io/), so the
// tests find tests/data and ../shared/data even when ctest does not pass the environment
// (cmake/cortexfold_helpers.cmake currently hands gtest_discover_tests a ;-list ENVIRONMENT,
// of which only the first entry, OMP_NUM_THREADS, reaches the tests).
#include <cstdlib>
#include <filesystem>
#include <string>

#include "testutil.hpp"

namespace cf::test {

/// Repository root, from this file's path (…/tests/io/io_test_paths.hpp).
inline std::filesystem::path io_repo_root() {
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
}

/// tests/data of the repository.
inline std::filesystem::path io_test_data_dir() {
  if (std::getenv("CORTEXFOLD_SOURCE_DIR")) return test_data_dir();
  return io_repo_root() / "tests" / "data";
}

/// A shared data file, or empty when absent (default location: <repo>/../shared/data).
inline std::string io_shared_file(const std::string& name) {
  if (std::getenv("CORTEXFOLD_SHARED_DIR")) return shared_file(name);
  const auto p = io_repo_root().parent_path() / "shared" / "data" / name;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

}  // namespace cf::test

/// CF_REQUIRE_SHARED with the fallback above.
#define CF_IO_REQUIRE_SHARED(var, name)                                                        \
  const std::string var = ::cf::test::io_shared_file(name);                                    \
  if (var.empty()) {                                                                           \
    GTEST_SKIP() << "../shared/data/" << (name)                                                 \
                 << " is absent (set CORTEXFOLD_SHARED_DIR to the shared folder to run this)"; \
  }
