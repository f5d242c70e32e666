#include "host/study/figures.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>

#include "cortexfold/version.hpp"
#include "host/core/error.hpp"

namespace cf {
namespace fs = std::filesystem;

namespace {

fs::path self_exe() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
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

// `exe` lies inside `dir` (both made canonical where they exist).
bool inside(const fs::path& exe, const fs::path& dir) {
  std::error_code ec;
  const fs::path d = fs::weakly_canonical(dir, ec);
  if (ec || d.empty()) return false;
  const fs::path e = fs::weakly_canonical(exe, ec);
  if (ec) return false;
  const auto [end, _] = std::mismatch(d.begin(), d.end(), e.begin(), e.end());
  return end == d.end();
}

constexpr const char* kFormats[] = {"png", "pdf", "svg"};

}  // namespace

std::vector<fs::path> plot_script_candidates() {
  std::vector<fs::path> c;
  if (const std::string s = env("CORTEXFOLD_PLOT_SCRIPT"); !s.empty()) c.emplace_back(s);
  const fs::path exe = self_exe();
  if (!exe.empty())
    c.push_back((exe.parent_path() / ".." / "share" / "cortexfold" / "plot_study.py").lexically_normal());
  if (const std::string d = env("CORTEXFOLD_DATA_DIR"); !d.empty()) c.push_back(fs::path(d) / "plot_study.py");
  if (!exe.empty() && inside(exe, kBinaryDir)) c.push_back(fs::path(kSourceDir) / "scripts" / "plot_study.py");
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
                "); install cortexfold (`cmake --install`, which puts it in <prefix>/share/cortexfold), "
                "or set CORTEXFOLD_DATA_DIR to the folder holding it or CORTEXFOLD_PLOT_SCRIPT to its path");
}

std::vector<std::string> parse_figure_formats(const std::string& list, const std::string& what) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = list.find(',', pos);
    std::string f = list.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    f.erase(0, f.find_first_not_of(' '));
    f.erase(f.find_last_not_of(' ') + 1);
    for (char& ch : f) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (f.empty()) throw UsageError(what + " '" + list + "': an empty format; give e.g. png,pdf,svg");
    if (std::find(std::begin(kFormats), std::end(kFormats), f) == std::end(kFormats))
      throw UsageError(what + ": format '" + f + "' is not one of png, pdf, svg");
    if (std::find(out.begin(), out.end(), f) != out.end())
      throw UsageError(what + ": format '" + f + "' is given twice");
    out.push_back(f);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

void make_figures(const fs::path& summary, const fs::path& outdir, const FigureOptions& opt) {
  const fs::path script = find_plot_script();
  std::string formats;
  for (const std::string& f : opt.formats) formats += (formats.empty() ? "" : ",") + f;
  const std::string cmd = fmt::format("/usr/bin/python3 {} {} --outdir {} --format {} --dpi {}{}",
                                      sh_quote(script.string()), sh_quote(summary.string()), sh_quote(outdir.string()),
                                      formats, opt.dpi, opt.quiet ? " > /dev/null" : "");
  spdlog::debug("figures: {}", cmd);
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    throw IoError("the figures were not made (" + cmd + " failed); the summary " + summary.string() +
                  " is complete: rerun that command after installing python3-matplotlib and python3-h5py");
}

void make_figures(const fs::path& summary, const fs::path& outdir, bool quiet) {
  FigureOptions opt;
  opt.quiet = quiet;
  make_figures(summary, outdir, opt);
}

}  // namespace cf
