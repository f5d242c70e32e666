#pragma once
// Runs scripts/h5check.py (the independent, h5py-based checker of docs/hdf5-schema.md) on a
// file written by a test.
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cortexfold/version.hpp"

namespace cf::test {

inline const char* python_path() { return "/usr/bin/python3"; }

inline std::filesystem::path h5check_path() {
  // ctest sets CORTEXFOLD_SOURCE_DIR; the configured source folder is the fallback.
  const char* src = std::getenv("CORTEXFOLD_SOURCE_DIR");
  return std::filesystem::path(src ? src : cf::kSourceDir) / "scripts" / "h5check.py";
}

/// True when /usr/bin/python3 imports h5py and the script exists (h5check exits 77 otherwise).
inline bool have_h5check() {
  return std::filesystem::exists(python_path()) && std::filesystem::exists(h5check_path()) &&
         std::system("/usr/bin/python3 -c 'import h5py' > /dev/null 2>&1") == 0;
}

/// `h5check.py schema FILE`; returns its exit code, its output in *out.
inline int h5check_schema(const std::filesystem::path& file, std::string* out) {
  const std::filesystem::path log = file.string() + ".h5check.log";
  const std::string cmd = std::string(python_path()) + " '" + h5check_path().string() + "' schema '" + file.string() +
                          "' > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Same shape and the same bytes (NaN == NaN): Eigen matrices and vectors.
template <class M>
bool same_bits(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(typename M::Scalar) * a.size()) == 0);
}

}  // namespace cf::test
