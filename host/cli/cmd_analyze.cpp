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

namespace cf::cli {
namespace {

struct AnalyzeArgs {
  std::string file, texture = "A1", mass = "consistent";
  std::vector<long long> steps;
  double smooth_time = -1;
  bool smooth_time_given = false;
  int eigenpairs = 10;
  bool no_map_back = false;
};

// Why an existing /analysis/<step> group cannot be kept for this request, or "" when it can: a
// status other than OK (a failed analysis is retried), or options other than those recorded
// with it (texture and smoothing time, mass, eigenpairs, mapping back).
std::string stale_analysis_reason(const h5::File& f, const std::string& g, const analysis::CompareOptions& opt,
                                  double T, bool mapped_back) {
  if (!f.has_attr(g, "status")) return "the earlier analysis recorded no status";
  const std::string status = f.attr_string(g, "status");
  if (status != "OK") return "the earlier analysis failed (" + status.substr(0, 120) + ")";
  const std::string sm = g + "/textures/" + analysis::to_string(opt.texture) + "_smoothed";
  if (!f.exists(sm)) return "the earlier analysis smoothed another texture";
  if (!f.has_attr(sm, "T") || f.attr_double(sm, "T") != T) return "the earlier analysis used another smoothing time";
  if (!f.has_attr(g + "/eigen", "mass") || f.attr_string(g + "/eigen", "mass") != analysis::to_string(opt.mass))
    return "the earlier analysis used another mass matrix";
  if (!f.has_attr(g + "/eigen", "n_requested") || f.attr_int(g + "/eigen", "n_requested") != opt.eigen.num_pairs)
    return "the earlier analysis computed another number of eigenpairs";
  if (!f.has_attr(g, "mapped_back") || (f.attr_int(g, "mapped_back") != 0) != mapped_back)
    return "the earlier analysis was mapped back differently";
  return "";
}

void run(const AnalyzeArgs& a) {
  using namespace cf::analysis;
  CompareOptions opt;
  if (a.texture == "A1")
    opt.texture = TextureKind::A1;
  else if (a.texture == "A2")
    opt.texture = TextureKind::A2;
  else if (a.texture == "A1curv")
    opt.texture = TextureKind::A1Curvature;
  else
    throw UsageError("--texture '" + a.texture + "': use A1, A2 or A1curv");
  if (a.mass != "consistent" && a.mass != "lumped") throw UsageError("--mass: use consistent or lumped");
  opt.mass = a.mass == "lumped" ? MassKind::Lumped : MassKind::Consistent;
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
  if (!a.no_map_back && f.exists("/perturbation/M_inv")) {
    auto m = f.read_double("/perturbation/M_inv");
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Minv(i, j) = m[static_cast<size_t>(3 * i + j)];
  }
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
    const std::string g = "/analysis/" + h5::snapshot_group_name(s).substr(std::string("/snapshots/").size());
    const auto snap = h5::read_snapshot(f, s, false);
    SurfaceMesh surf{snap.surface_positions, tri, fmt::format("{} step {}", a.file, s)};
    for (Eigen::Index i = 0; i < surf.V.rows(); ++i) surf.V.row(i) = (Minv * surf.V.row(i).transpose()).transpose();
    const real_t T = a.smooth_time_given ? a.smooth_time : default_smoothing_time(surface_area(surf));
    if (f.exists(g)) {
      const std::string stale = stale_analysis_reason(f, g, opt, T, !Minv.isIdentity());
      if (stale.empty()) {
        fmt::print("step {}: already analysed, kept\n", s);
        ++kept;
        continue;
      }
      fmt::print("step {}: {}, recomputed\n", s, stale);
      if (H5Ldelete(f.id(), g.c_str(), H5P_DEFAULT) < 0)
        throw IoError(fmt::format("{}: cannot remove the old group {} to recompute it", a.file, g));
    }
    try {
      SurfaceAnalysis r = analyze_surface(surf, opt, T);
      write_surface_analysis(f, g, surf, r, opt, T);
      f.set_attr(g, "mapped_back", static_cast<std::int64_t>(!Minv.isIdentity()));
      fmt::print(
          "step {} (t = {:.4g}): status {}, selection (u{}, u{}, u{}), map flipped {}, degree {:.3f}, GI {:.4f}\n", s,
          snap.t, r.status, r.selection.index[0], r.selection.index[1], r.selection.index[2], r.quality.flipped,
          r.quality.degree, r.shape.gyrification_index);
      done += r.status == "OK";
      failed += r.status != "OK";
    } catch (const DataError& e) {
      // The surface of this snapshot is refused by the input checks (e.g. it touches itself):
      // record why and go on with the other snapshots.
      f.create_group(g);
      f.set_attr(g, "status", std::string("INPUT: ") + e.what());
      fmt::print("step {}: not analysed: {}\n", s, e.what());
      ++failed;
    } catch (const NumericalError& e) {
      // A computation of the analysis failed on this surface (e.g. the convex hull): the same,
      // so the other snapshots' work is kept.
      f.create_group(g);
      f.set_attr(g, "status", std::string("NUMERICAL: ") + e.what());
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
  sub->add_option("--texture", a->texture, "texture to smooth: A1 (the paper's), A2, A1curv");
  auto* smooth_opt =
      sub->add_option("--smooth-time", a->smooth_time, "heat smoothing time T, length^2 (default 5e-4 area/4pi)");
  sub->add_option("--eigenpairs", a->eigenpairs, "Laplace-Beltrami eigenpairs (default 10)");
  sub->add_option("--mass", a->mass, "consistent (default) or lumped");
  sub->add_flag("--no-map-back", a->no_map_back,
                "analyse the perturbed surfaces as simulated (default: map back by M_ab^-1)");
  sub->callback([a, smooth_opt] {
    a->smooth_time_given = smooth_opt->count() > 0;
    run(*a);
  });
}

}  // namespace cf::cli
