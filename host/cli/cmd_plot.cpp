// `cortexfold plot STUDY_DIR_OR_SUMMARY [-o DIR] [--format png,pdf,svg] [--dpi N] [--quiet]`
// Regenerates every figure of a study from its summary.h5 (docs/hdf5-schema.md, "study
// summary") with the figure script the study itself runs (host/study/figures.hpp:
// $CORTEXFOLD_PLOT_SCRIPT, <bindir>/../share/cortexfold, $CORTEXFOLD_DATA_DIR, the source tree of
// a build-tree binary) under /usr/bin/python3. A folder means its summary.h5; the figures go to
// <summary folder>/figures unless -o/--out says otherwise; each figure once per format.
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "host/cli/commands.hpp"
#include "host/core/error.hpp"
#include "host/core/log.hpp"
#include "host/output/h5file.hpp"
#include "host/output/study_summary.hpp"
#include "host/study/figures.hpp"

namespace cf::cli {
namespace {
namespace fs = std::filesystem;

struct PlotArgs {
  std::string input, outdir, formats = "png";
  FigureOptions fig;
};

void run(PlotArgs& a) {
  std::error_code ec;
  a.fig.formats = parse_figure_formats(a.formats, "--format");
  fs::path summary = a.input;
  if (fs::is_directory(summary, ec)) summary /= "summary.h5";
  if (!fs::exists(summary, ec))
    throw UsageError(summary.string() + ": no such file; give a study folder (holding summary.h5) or a summary.h5");
  if (!fs::is_regular_file(summary, ec))
    throw UsageError(summary.string() + ": not a regular file; give a study folder or its summary.h5");
  // Read before the script runs, so a file that is not a complete study summary is refused
  // here with the object that is missing (DataError/IoError naming the file).
  const h5::StudySummaryRecord s = h5::read_study_summary(h5::File::open_read(summary));
  const fs::path outdir = a.outdir.empty() ? fs::absolute(summary).parent_path() / "figures" : fs::path(a.outdir);
  if (fs::exists(outdir, ec) && !fs::is_directory(outdir, ec))
    throw UsageError("--outdir " + outdir.string() + ": exists and is not a folder");
  fs::create_directories(outdir, ec);
  if (ec) throw IoError(outdir.string() + ": cannot create the figure folder (" + ec.message() + ")");
  make_figures(summary, outdir, a.fig);
  if (!a.fig.quiet)
    fmt::print("figures of study '{}' ({} x {} members, {} steps) in {}\n", s.study, s.grid_a.size(), s.grid_b.size(),
               s.steps.size(), outdir.string());
}

}  // namespace

void register_plot(CLI::App& app) {
  auto a = std::make_shared<PlotArgs>();
  auto* sub = app.add_subcommand("plot", "regenerate a study's figures from its summary.h5 (scripts/plot_study.py)");
  sub->add_option("study", a->input, "study output folder, or its summary.h5")->required();
  sub->add_option("-o,--out,--outdir", a->outdir, "folder for the figures (default: <summary folder>/figures)");
  sub->add_option("--format", a->formats, "comma-separated file formats: png, pdf, svg (pdf and svg are vector)")
      ->capture_default_str();
  sub->add_option("--dpi", a->fig.dpi, "raster resolution of PNGs and of the surface panels in PDF/SVG")
      ->check(CLI::Range(kMinFigureDpi, kMaxFigureDpi))
      ->capture_default_str();
  sub->callback([a] {
    a->fig.quiet = !log::show_info();  // -q/--quiet, CORTEXFOLD_LOG_LEVEL (host/core/log.hpp)
    run(*a);
  });
}

}  // namespace cf::cli
