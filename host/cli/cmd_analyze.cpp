// `cortexfold analyze run.h5 [--steps s1,s2,..] [--texture A1|A2|A1curv] [--smooth-time T]
//  [--eigenpairs N] [--mass consistent|lumped] [--no-map-back]`
// Adds /analysis/<step> (docs/hdf5-schema.md §3) for every snapshot of a simulation result:
// curvature textures, smoothing, Laplace-Beltrami eigenpairs, nodal domains, selection, sphere
// map and its quality. The file is edited on a copy and renamed over the original when every
// snapshot is done (an interrupted analyze leaves the original untouched).
#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "host/analysis/analysis_h5.hpp"
#include "host/analysis/compare.hpp"
#include "host/analysis/smoothing.hpp"
#include "host/cli/commands.hpp"
#include "host/core/error.hpp"
#include "host/core/output_path.hpp"
#include "host/output/h5file.hpp"
#include "host/output/schema.hpp"
#include "host/output/surface_analysis.hpp"

namespace cf::cli {
namespace {

// Defaults: CompareOptions{} (host/analysis/compare.hpp), as `compare` and a study's [analysis].
struct AnalyzeArgs {
  std::string file, texture = cf::analysis::to_string(cf::analysis::CompareOptions{}.texture),
                    mass = cf::analysis::to_string(cf::analysis::CompareOptions{}.mass);
  std::vector<long long> steps;
  double smooth_time = -1;
  bool smooth_time_given = false;
  int eigenpairs = cf::analysis::CompareOptions{}.eigen.num_pairs;
  bool no_map_back = false;
};

void run(const AnalyzeArgs& a) {
  using namespace cf::analysis;
  CompareOptions opt;
  opt.texture = parse_texture(a.texture, "--texture");
  opt.mass = parse_mass(a.mass, "--mass");
  if (a.eigenpairs < 8) throw UsageError("--eigenpairs must be >= 8 (lambda0 + six + one)");
  opt.eigen.num_pairs = a.eigenpairs;
  if (a.smooth_time_given && !(std::isfinite(a.smooth_time) && a.smooth_time > 0))
    throw UsageError(
        fmt::format("--smooth-time {}: the smoothing time must be a finite length^2 > 0 (leave the option "
                    "out for the default 5e-4 area/4pi)",
                    a.smooth_time));

  // The file is rewritten (through a copy in its folder): a folder that refuses the copy is
  // reported before any work, in analyze's terms. A path that is no regular file is left to the
  // input checks of open_update.
  std::error_code ec;
  if (std::filesystem::is_regular_file(a.file, ec)) {
    check_output_paths({{a.file, "result file", "copy the file to a writable folder and analyse the copy"}}, {});
    // Copies left by an analyze killed mid-way (host/core/atomic_file.hpp) are never reused.
    const std::filesystem::path p(a.file);
    remove_stale_temporaries_in(p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path(),
                                p.filename().string());
  }
  h5::File f = h5::File::open_update(a.file);
  if (!h5::has_surface_group(f))
    throw DataError("h5-schema", a.file + ": no /mesh/surface group: is this a `cortexfold simulate` result?");
  const MatX3i tri = h5::read_surface_group(f).triangles_local;
  Eigen::Matrix3d Minv = Eigen::Matrix3d::Identity();
  if (!a.no_map_back && h5::has_perturbation(f)) Minv = h5::read_perturbation(f).M_inv;
  std::vector<long long> steps = a.steps;
  const auto all = h5::list_snapshots(f);
  if (all.empty())
    throw DataError("h5-schema", a.file +
                                     ": the file holds no snapshots (/snapshots is empty or absent); analyse a "
                                     "result of `cortexfold simulate`");
  if (steps.empty()) steps.assign(all.begin(), all.end());
  for (long long s : steps)
    if (!std::binary_search(all.begin(), all.end(), s))
      throw UsageError(fmt::format("--steps: {} has no snapshot at step {}", a.file, s));
  int done = 0, failed = 0, kept = 0;
  for (long long s : steps) {
    const bool mapped_back = !Minv.isIdentity();
    const auto snap = h5::read_snapshot(f, s, false);
    SurfaceMesh surf{snap.surface_positions, tri, fmt::format("{} step {}", a.file, s)};
    for (Eigen::Index i = 0; i < surf.V.rows(); ++i) surf.V.row(i) = (Minv * surf.V.row(i).transpose()).transpose();
    const real_t T = a.smooth_time_given ? a.smooth_time : default_smoothing_time(surface_area(surf));
    if (h5::has_snapshot_analysis(f, s)) {
      const std::string stale = h5::stale_snapshot_analysis_reason(
          f, s, analysis::to_string(opt.texture), T, analysis::to_string(opt.mass), opt.eigen.num_pairs, mapped_back);
      if (stale.empty()) {
        fmt::print("step {}: already analysed, kept\n", s);
        ++kept;
        continue;
      }
      fmt::print("step {}: {}, recomputed\n", s, stale);
      h5::remove_snapshot_analysis(f, s);
    }
    try {
      SurfaceAnalysis r = analyze_surface(surf, opt, T);
      h5::SnapshotAnalysisRecord rec;
      rec.step = s;
      rec.analysis = surface_analysis_record(surf, r, opt, T);
      rec.mapped_back = mapped_back;
      h5::write_snapshot_analysis(f, rec);
      fmt::print(
          "step {} (t = {:.4g}): status {}, selection (u{}, u{}, u{}), map flipped {}, degree {:.3f}, GI {:.4f}\n", s,
          snap.t, r.status, r.selection.index[0], r.selection.index[1], r.selection.index[2], r.quality.flipped,
          r.quality.degree, r.shape.gyrification_index);
      // Fold descriptors (host/analysis/descriptors.hpp): wavelength of A2's spectrum on the map.
      fmt::print("step {}: fold wavelength {:.4g} (degree {} of {}..{}, band rms of H {:.3g}, {}), max SD {:.4g}\n", s,
                 r.wavelength.wavelength, r.wavelength.degree, r.wavelength.l_min, r.wavelength.l_max,
                 r.wavelength.band_rms, r.wavelength.status,
                 r.sulcal_depth.size() > 0 ? r.sulcal_depth.maxCoeff() : 0.0);
      done += r.status == "OK";
      failed += r.status != "OK";
    } catch (const DataError& e) {
      // The surface of this snapshot is refused by the input checks (e.g. it touches itself):
      // record why and go on with the other snapshots.
      h5::SnapshotAnalysisRecord rec;
      rec.step = s;
      rec.refused = e.what();
      h5::write_snapshot_analysis(f, rec);
      fmt::print("step {}: not analysed: {}\n", s, e.what());
      ++failed;
    } catch (const NumericalError& e) {
      // A computation of the analysis failed on this surface (e.g. the convex hull): the same,
      // so the other snapshots' work is kept.
      h5::SnapshotAnalysisRecord rec;
      rec.step = s;
      rec.refused = e.what();
      rec.refusal_kind = h5::RefusalKind::Numerical;
      h5::write_snapshot_analysis(f, rec);
      fmt::print("step {}: not analysed: {}\n", s, e.what());
      ++failed;
    }
  }
  f.commit();
  fmt::print("{}: {} snapshots analysed OK, {} kept from earlier, {} with a non-OK status\n", a.file, done, kept,
             failed);
  if (failed > 0)
    throw DataError("analysis-status", a.file + ": " + std::to_string(failed) +
                                           " snapshot(s) with a non-OK status (see /analysis/<step> status)");
}

}  // namespace

void register_analyze(CLI::App& app) {
  auto a = std::make_shared<AnalyzeArgs>();
  auto* sub = app.add_subcommand("analyze", "add the spectral analysis of every snapshot to a simulation result");
  sub->add_option("file", a->file, "result of `cortexfold simulate` (edited atomically)")->required();
  sub->add_option("--steps", a->steps, "only these snapshot steps")->delimiter(',');
  sub->add_option("--texture", a->texture, "texture to smooth: " + cf::analysis::texture_help())->capture_default_str();
  auto* smooth_opt =
      sub->add_option("--smooth-time", a->smooth_time, "heat smoothing time T, length^2 (default 5e-4 area/4pi)");
  sub->add_option("--eigenpairs", a->eigenpairs, "Laplace-Beltrami eigenpairs (>= 8)")->capture_default_str();
  sub->add_option("--mass", a->mass, "mass matrix of smoothing and eigenproblem: " + cf::analysis::mass_names())
      ->capture_default_str();
  sub->add_flag("--no-map-back", a->no_map_back,
                "analyse the perturbed surfaces as simulated (default: map back by M_ab^-1)");
  sub->callback([a, smooth_opt] {
    a->smooth_time_given = smooth_opt->count() > 0;
    run(*a);
  });
}

}  // namespace cf::cli
