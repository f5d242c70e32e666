// `cortexfold compare A B`: the spectral comparison of two closed surfaces (analysis.md,
// docs/analysis-pipeline.md): curvature texture, heat smoothing, Laplace-Beltrami spherical
// maps, resampling, Pearson correlations both ways. Prints the correlations, the chosen
// eigenfunctions and the map quality; optional HDF5 (--out), VTU (--vtu) and GIFTI (--gifti)
// outputs. Exit 0 when the comparison status is OK, 1 otherwise (after writing the outputs,
// so a failed map can be inspected), 2 for bad options.
#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "host/analysis/analysis_h5.hpp"
#include "host/analysis/compare.hpp"
#include "host/analysis/smoothing.hpp"
#include "host/cli/commands.hpp"
#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/output_path.hpp"
#include "host/io/surface_io.hpp"
#include "host/io/vtu.hpp"
#include "host/output/comparison.hpp"
#include "host/output/h5file.hpp"

namespace cf::cli {
namespace {

using namespace cf::analysis;

// Defaults: CompareOptions{} (host/analysis/compare.hpp), as `analyze` and a study's [analysis].
struct CompareCli {
  std::string a, b;
  std::string texture = to_string(CompareOptions{}.texture);
  double smooth_time = CompareOptions{}.smooth_time;
  int smooth_steps = CompareOptions{}.smooth_steps;
  int eigenpairs = CompareOptions{}.eigen.num_pairs;
  std::string mass = to_string(CompareOptions{}.mass);
  double max_flipped = CompareOptions{}.gate.max_flipped_area_fraction;
  std::string out, vtu, gifti;
};

std::vector<std::pair<std::string, Eigen::VectorXd>> vertex_fields(const SurfaceAnalysis& r,
                                                                   const Eigen::VectorXd& other_resampled) {
  std::vector<std::pair<std::string, Eigen::VectorXd>> f = {
      {"A1", r.a1}, {"A1_curv", r.a1_curvature}, {"A2", r.a2}, {"texture_smoothed", r.texture}};
  if (other_resampled.size() == r.texture.size()) f.emplace_back("other_texture_resampled", other_resampled);
  if (r.selection.aligned.cols() > 0)
    for (Eigen::Index k = 1; k < r.selection.aligned.cols(); ++k)
      f.emplace_back(fmt::format("u{}", k), r.selection.aligned.col(k));
  return f;
}

void print_surface(const char* tag, const SurfaceMesh& s, const SurfaceAnalysis& r) {
  fmt::print("{} {}: {} vertices, {} triangles; area {:.6g}, volume {:.6g}, gyrification index {:.4f}", tag, s.source,
             s.num_vertices(), s.num_faces(), r.shape.area, r.shape.volume, r.shape.gyrification_index);
  if (r.check.degenerate_faces > 0) fmt::print(", {} degenerate triangles (area clamped)", r.check.degenerate_faces);
  fmt::print("\n  eigenvalues ({}, residual {:.1e}, U^T M U - I {:.1e}):", r.eig.backend, r.eig.max_residual,
             r.eig.orthonormality_error);
  for (Eigen::Index k = 0; k < r.eig.values.size(); ++k) fmt::print(" {:.6g}", r.eig.values[k]);
  fmt::print("\n  nodal domains of u1..u{}: {}\n", r.selection.nodal_count.size(),
             fmt::join(r.selection.nodal_count, " "));
  if (r.selection.ok()) {
    const char* axes = "xyz";
    fmt::print("  chosen eigenfunctions:");
    for (int d = 0; d < 3; ++d)
      fmt::print(" {}: {}u{} (corr {:+.4f})", axes[d], r.selection.sign[d] < 0 ? "-" : "+", r.selection.index[d],
                 r.selection.corr[d]);
    fmt::print(
        "\n  spherical map: {} flipped triangles (area fraction {:.3g}), degree {:.9f}, spherical "
        "triangle area min {:.3g} max {:.3g} sr -> {}\n",
        r.quality.flipped, r.quality.flipped_area_fraction, r.quality.degree, r.quality.min_spherical_area,
        r.quality.max_spherical_area, r.gate_passed ? "passes the gate" : "FAILS the gate");
  } else {
    fmt::print("  no spherical map: fewer than 3 of u1..u6 have exactly 2 nodal domains (status NODAL)\n");
  }
  fmt::print("  fold wavelength {:.4g} (degree {} of {}..{}, band rms of H {:.3g}, {}), max sulcal depth {:.4g}\n",
             r.wavelength.wavelength, r.wavelength.degree, r.wavelength.l_min, r.wavelength.l_max,
             r.wavelength.band_rms, r.wavelength.status, r.sulcal_depth.size() > 0 ? r.sulcal_depth.maxCoeff() : 0.0);
  fmt::print("  status: {}\n", r.status);
}

void run_compare(const CompareCli& c) {
  CompareOptions opt;
  opt.texture = parse_texture(c.texture, "--texture");
  opt.mass = parse_mass(c.mass, "--mass");
  opt.smooth_time = c.smooth_time;
  opt.smooth_steps = c.smooth_steps;
  opt.eigen.num_pairs = c.eigenpairs;
  opt.gate.max_flipped_area_fraction = c.max_flipped;
  if (c.eigenpairs < opt.selection.last + 1)
    throw UsageError(
        fmt::format("--eigenpairs {} is too few: the selection looks at u1..u{}, so at least {} are needed",
                    c.eigenpairs, opt.selection.last, opt.selection.last + 1));
  // Every output refused up front (a device, a folder, an input, another output, a folder that is
  // not writable), before the surfaces are read.
  std::vector<CommandPath> outputs;
  if (!c.out.empty()) outputs.push_back({c.out, "--out", ""});
  for (const char* side : {"_A.vtu", "_B.vtu"})
    if (!c.vtu.empty()) outputs.push_back({c.vtu + side, "--vtu", "choose another --vtu PREFIX"});
  for (const char* side : {"_A.func.gii", "_B.func.gii"})
    if (!c.gifti.empty()) outputs.push_back({c.gifti + side, "--gifti", "choose another --gifti PREFIX"});
  check_output_paths(outputs, {{c.a, "A", ""}, {c.b, "B", ""}});

  SurfaceMesh A = read_surface(c.a), B = read_surface(c.b);
  if (A.source.empty()) A.source = c.a;
  if (B.source.empty()) B.source = c.b;
  const CompareResult r = compare_surfaces(A, B, opt);

  print_surface("A", A, r.a);
  print_surface("B", B, r.b);
  fmt::print("texture {} smoothed with T = {:.6g} length^2 ({} steps, smoothing length sqrt(2T) = {:.4g}), mass {}\n",
             to_string(opt.texture), r.smooth_time, opt.smooth_steps, std::sqrt(2 * r.smooth_time),
             to_string(opt.mass));
  if (r.status == "OK") {
    fmt::print("resampling A->B: {} queries, {} fallbacks ({} walked, {} clamped); B->A: {} queries, {} fallbacks\n",
               r.stats_ab.queries, r.stats_ab.fallbacks(), r.stats_ab.walked, r.stats_ab.clamped, r.stats_ba.queries,
               r.stats_ba.fallbacks());
  }
  fmt::print("correlation A->B: plain {:.6f}, area-weighted {:.6f}\n", r.r_ab.r, r.r_ab_weighted.r);
  fmt::print("correlation B->A: plain {:.6f}, area-weighted {:.6f}\n", r.r_ba.r, r.r_ba_weighted.r);
  fmt::print("status: {}\n", r.status);

  if (!c.out.empty()) {
    h5::File f = h5::File::create(c.out);
    h5::write_comparison(
        f, comparison_record(
               A, B, r, opt,
               fmt::format("cortexfold compare {} {} --texture {} --smooth-time {} --eigenpairs {} --mass {}", c.a, c.b,
                           c.texture, c.smooth_time, c.eigenpairs, c.mass),
               omp_get_max_threads()));
    f.commit();
    fmt::print("wrote {}\n", c.out);
  }
  if (!c.vtu.empty()) {
    for (int side = 0; side < 2; ++side) {
      const SurfaceMesh& s = side == 0 ? A : B;
      const SurfaceAnalysis& sa = side == 0 ? r.a : r.b;
      const std::string path = c.vtu + (side == 0 ? "_A.vtu" : "_B.vtu");
      std::vector<std::pair<std::string, MatX3r>> vec;
      if (sa.sphere.rows() > 0) vec.emplace_back("sphere", sa.sphere);
      write_surface_vtu(s, path, vertex_fields(sa, side == 0 ? r.b_on_a : r.a_on_b), vec);
      fmt::print("wrote {}\n", path);
    }
  }
  if (!c.gifti.empty()) {
    for (int side = 0; side < 2; ++side) {
      const SurfaceAnalysis& sa = side == 0 ? r.a : r.b;
      std::vector<SurfaceTexture> tex;
      for (const auto& [name, v] : vertex_fields(sa, side == 0 ? r.b_on_a : r.a_on_b))
        tex.push_back({name, std::vector<double>(v.data(), v.data() + v.size())});
      const std::string path = c.gifti + (side == 0 ? "_A.func.gii" : "_B.func.gii");
      write_gifti_textures(tex, path);
      fmt::print("wrote {}\n", path);
    }
  }
  if (r.status != "OK")
    throw NumericalError("comparison status " + r.status +
                         ": the correlations are undefined (see the per-surface status above; NODAL: fewer than three "
                         "of u1..u6 have two nodal domains; GATE: the spherical map is not bijective, raise "
                         "--max-flipped-fraction to accept it; EIGEN: an eigen post-check failed)");
}

}  // namespace

void register_compare(CLI::App& app) {
  auto opts = std::make_shared<CompareCli>();
  auto* sub = app.add_subcommand("compare",
                                 "compare two closed surfaces by spectral spherical maps and curvature "
                                 "correlation (prints correlations, chosen eigenfunctions, map quality)");
  sub->add_option("A", opts->a, "first surface (OFF, STL, PLY, GIFTI, or the surface of a .mesh/.msh/.vtu)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("B", opts->b, "second surface")->required()->check(CLI::ExistingFile);
  sub->add_option("--texture", opts->texture, "curvature texture: " + texture_help())->capture_default_str();
  auto* smooth_time =
      sub->add_option("--smooth-time", opts->smooth_time,
                      "heat-smoothing total time T in length^2 of the inputs (0: none; default: 5e-4 * area(A) / 4pi)");
  sub->add_option("--smooth-steps", opts->smooth_steps, "implicit Euler steps of the smoothing")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  sub->add_option("--eigenpairs", opts->eigenpairs, "Laplace-Beltrami eigenpairs to compute (>= 7)")
      ->check(CLI::Range(7, 500))
      ->capture_default_str();
  sub->add_option("--mass", opts->mass, "mass matrix of smoothing and eigenproblem: " + mass_names())
      ->capture_default_str();
  sub->add_option("--max-flipped-fraction", opts->max_flipped,
                  "map gate: largest accepted area fraction of flipped triangles (0: bijective maps only)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("-o,--out", opts->out, "HDF5 file with textures, eigenpairs, maps and correlations");
  sub->add_option("--vtu", opts->vtu, "write PREFIX_A.vtu and PREFIX_B.vtu (textures, eigenfunctions, sphere map)");
  sub->add_option("--gifti", opts->gifti, "write PREFIX_A.func.gii and PREFIX_B.func.gii (the same fields)");
  sub->callback([opts, smooth_time] {
    // Given, it is used as given: nan, inf or a negative value (the unset marker -1 included) is
    // refused, never replaced by the default.
    if (smooth_time->count() > 0 && !(std::isfinite(opts->smooth_time) && opts->smooth_time >= 0))
      throw UsageError(fmt::format(
          "--smooth-time {}: the smoothing time must be a finite length^2 >= 0 (0: none; leave the option out for "
          "the default 5e-4 area(A)/4pi)",
          opts->smooth_time));
    run_compare(*opts);
  });
}

}  // namespace cf::cli
