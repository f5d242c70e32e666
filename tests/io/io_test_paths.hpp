#pragma once
// Data paths for the I/O tests: thin names over testutil.hpp (which reads the environment
// first and falls back to the folders configured at build time).
#include <string>

#include "testutil.hpp"

namespace cf::test {

inline std::filesystem::path io_test_data_dir() { return test_data_dir(); }
inline std::string io_shared_file(const std::string& name) { return shared_file(name); }

}  // namespace cf::test

/// CF_REQUIRE_SHARED with the fallback above.
#define CF_IO_REQUIRE_SHARED(var, name)                                                        \
  const std::string var = ::cf::test::io_shared_file(name);                                    \
  if (var.empty()) {                                                                           \
    GTEST_SKIP() << "../shared/data/" << (name)                                                \
                 << " is absent (set CORTEXFOLD_SHARED_DIR to the shared folder to run this)"; \
  }
