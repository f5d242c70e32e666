#pragma once
// The study figures: scripts/plot_study.py run under /usr/bin/python3 on a summary.h5
// (`cortexfold study` after the summary, `cortexfold plot`).
//
// The script is found the way an installed program finds its data, first hit wins:
//   1. $CORTEXFOLD_PLOT_SCRIPT (the script's path; a missing file is an error, no fallback);
//   2. <folder of this executable>/../share/cortexfold/plot_study.py (the installed layout,
//      `cmake --install`; /proc/self/exe, so a moved prefix still works);
//   3. $CORTEXFOLD_DATA_DIR/plot_study.py (a binary moved away from its share/ folder);
//   4. the configured source tree's scripts/plot_study.py, only for an executable inside the
//      build folder it was configured in (kBinaryDir): an installed or copied binary never
//      reaches into a source tree.
// The script imports its sibling scripts/plot_*.py modules; all of them are installed together.
#include <filesystem>
#include <string>
#include <vector>

namespace cf {

/// The places searched, in order (the environment variables only when set).
std::vector<std::filesystem::path> plot_script_candidates();
/// The first candidate that is a regular file; IoError listing every place tried otherwise.
std::filesystem::path find_plot_script();

/// What the figures are written as.
struct FigureOptions {
  /// File formats, each figure written once per format: "png", "pdf", "svg" (pdf and svg are
  /// vector output; the surface panels are rasterised inside them at `dpi`).
  std::vector<std::string> formats{"png"};
  int dpi = 150;  ///< raster resolution (PNG, and the rasterised parts of PDF/SVG), 50..1200
  bool quiet = false;
};
/// The formats the script writes; "png,pdf" parsed into {"png", "pdf"}. UsageError naming
/// `what` (the option or key) for an unknown, empty or repeated format.
std::vector<std::string> parse_figure_formats(const std::string& list, const std::string& what);
inline constexpr int kMinFigureDpi = 50, kMaxFigureDpi = 1200;

/// Runs the script on `summary`, writing the figures into `outdir`. IoError when the script
/// cannot be found or fails (its message names the summary, which stays complete).
void make_figures(const std::filesystem::path& summary, const std::filesystem::path& outdir, const FigureOptions& opt);
/// PNG at the default resolution (`cortexfold study`).
void make_figures(const std::filesystem::path& summary, const std::filesystem::path& outdir, bool quiet);

}  // namespace cf
