#pragma once
// The study figures: scripts/plot_study.py run under /usr/bin/python3 on a summary.h5
// (`cortexfold study` after the summary, `cortexfold plot`).
//
// The script is found the way an installed program finds its data, first hit wins:
//   1. $CORTEXFOLD_PLOT_SCRIPT (the script's path);
//   2. $CORTEXFOLD_DATA_DIR/plot_study.py;
//   3. <folder of this executable>/../share/cortexfold/plot_study.py (the installed layout);
//   4. <folder of this executable>/../../scripts/plot_study.py and the configured source tree's
//      scripts/plot_study.py (a build tree: build/<preset>/cortexfold).
#include <filesystem>
#include <string>
#include <vector>

namespace cf {

/// The places searched, in order (the environment variables only when set).
std::vector<std::filesystem::path> plot_script_candidates();
/// The first candidate that is a regular file; IoError listing every place tried otherwise.
std::filesystem::path find_plot_script();

/// Runs the script on `summary`, writing the PNGs into `outdir`. IoError when the script cannot
/// be found or fails (its message names the summary, which stays complete).
void make_figures(const std::filesystem::path& summary, const std::filesystem::path& outdir, bool quiet);

}  // namespace cf
