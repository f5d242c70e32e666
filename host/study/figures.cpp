#include "host/study/figures.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

#include "cortexfold/version.hpp"
#include "host/core/error.hpp"

namespace cf {
namespace fs = std::filesystem;

namespace {

fs::path self_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

// Single-quoted for /bin/sh: ' becomes '\''.
std::string sh_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::vector<fs::path> plot_script_candidates() {
  std::vector<fs::path> c;
  if (const std::string s = env("CORTEXFOLD_PLOT_SCRIPT"); !s.empty()) c.emplace_back(s);
  if (const std::string d = env("CORTEXFOLD_DATA_DIR"); !d.empty()) c.push_back(fs::path(d) / "plot_study.py");
  if (const fs::path bin = self_dir(); !bin.empty()) {
    c.push_back((bin / ".." / "share" / "cortexfold" / "plot_study.py").lexically_normal());
    c.push_back((bin / ".." / ".." / "scripts" / "plot_study.py").lexically_normal());
  }
  c.push_back(fs::path(kSourceDir) / "scripts" / "plot_study.py");
  return c;
}

fs::path find_plot_script() {
  std::string tried;
  const auto cands = plot_script_candidates();
  // An explicit $CORTEXFOLD_PLOT_SCRIPT that is missing is an error, not a reason to fall back.
  if (const std::string s = env("CORTEXFOLD_PLOT_SCRIPT"); !s.empty() && !fs::is_regular_file(s))
    throw IoError("$CORTEXFOLD_PLOT_SCRIPT = " + s + ": no such file (it names scripts/plot_study.py)");
  for (const fs::path& p : cands) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p;
    tried += (tried.empty() ? "" : ", ") + p.string();
  }
  throw IoError("the figure script plot_study.py was not found (tried " + tried +
                "); set CORTEXFOLD_PLOT_SCRIPT to its path or CORTEXFOLD_DATA_DIR to its folder");
}

void make_figures(const fs::path& summary, const fs::path& outdir, bool quiet) {
  const fs::path script = find_plot_script();
  const std::string cmd =
      fmt::format("/usr/bin/python3 {} {} --outdir {}{}", sh_quote(script.string()), sh_quote(summary.string()),
                  sh_quote(outdir.string()), quiet ? " > /dev/null" : "");
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    throw IoError("the figures were not made (" + cmd + " failed); the summary " + summary.string() +
                  " is complete: rerun that command after installing python3-matplotlib and python3-h5py");
}

}  // namespace cf
