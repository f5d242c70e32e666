#pragma once
// Helpers shared by the GoogleTest suites.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cortexfold/version.hpp"

namespace cf::test {

/// Folder of the read-only shared data (../shared/data next to the repository), from the
/// CORTEXFOLD_SHARED_DIR environment variable that ctest sets. Empty when absent.
inline std::filesystem::path shared_data_dir() {
  const char* d = std::getenv("CORTEXFOLD_SHARED_DIR");
  if (!d) d = cf::kSharedDir;  // configured as <source>/../shared
  std::filesystem::path p = std::filesystem::path(d) / "data";
  if (!std::filesystem::is_directory(p)) return {};
  return p;
}

/// Path of one shared data file, or empty when it is in none of: the shared data folder
/// above, $CORTEXFOLD_DATA, <source>/data (where scripts/fetch-data.sh puts the same files).
inline std::string shared_file(const std::string& name) {
  std::vector<std::filesystem::path> dirs{shared_data_dir()};
  if (const char* d = std::getenv("CORTEXFOLD_DATA")) dirs.emplace_back(d);
  const char* src = std::getenv("CORTEXFOLD_SOURCE_DIR");
  dirs.push_back(std::filesystem::path(src ? src : cf::kSourceDir) / "data");
  for (const auto& dir : dirs)
    if (!dir.empty() && std::filesystem::is_regular_file(dir / name)) return (dir / name).string();
  return {};
}

/// The repository's tests/data folder.
inline std::filesystem::path test_data_dir() {
  const char* d = std::getenv("CORTEXFOLD_SOURCE_DIR");
  return std::filesystem::path(d ? d : cf::kSourceDir) / "tests" / "data";
}

/// A fresh scratch folder under the build tree (removed at the start, not at the end, so a
/// failing test leaves its files to look at).
inline std::filesystem::path scratch_dir(const std::string& name) {
  const char* b = std::getenv("CORTEXFOLD_BINARY_DIR");
  std::filesystem::path p = std::filesystem::path(b ? b : cf::kBinaryDir) / "test-scratch" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace cf::test

/// Skips the current test with a clear message when a shared data file is absent.
#define CF_REQUIRE_SHARED(var, name)                                                      \
  const std::string var = ::cf::test::shared_file(name);                                  \
  if (var.empty()) {                                                                      \
    GTEST_SKIP() << "../shared/data/" << (name)                                           \
                 << " is absent (set CORTEXFOLD_SHARED_DIR to the shared folder, or run " \
                    "scripts/fetch-data.sh, to run this)";                                \
  }
