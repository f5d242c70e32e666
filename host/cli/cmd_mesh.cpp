// `cortexfold mesh`: tet-mesh generation with gmsh.
//   cortexfold mesh ellipsoid --axes a,b,c --size h [--graded --core-size H [--fine-depth d]
//                             [--grade-width w]] [--algorithm hxt|delaunay] [--threads N] -o out
//   cortexfold mesh from-surface SURFACE [--size h | --cortex-elements N] [--graded [--core-size H]
//                             [--fine-depth d] [--grade-width w]] [--subdivide K] [--smooth-taubin I]
//                             [--config model.toml] [--rate R] [--algorithm ...] [--threads N] -o out
// Output format from the extension (.mesh = Netgen neutral, .vtu = VTU) or --format
// (netgen|medit|vtu). Prints counts, volume, quality, wall time and peak RSS, and a greppable
// "PERFORMANCE" line, then the predicted cost of a run to t = 1 of the default (or --config) model.
#include <fmt/format.h>
#include <sys/resource.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <sstream>

#include "host/cli/commands.hpp"
#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/log.hpp"
#include "host/core/output_path.hpp"
#include "host/core/progress.hpp"
#include "host/gen/generate.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/mesh_io_units.hpp"
#include "host/io/surface_io.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/quality.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "host/mesh/surface_prep.hpp"
#include "host/sim/run.hpp"
#include "host/sim/sim_config.hpp"

namespace cf::cli {
namespace {

struct CommonOptions {
  std::string out;
  std::string format = "auto";
  std::string algorithm = "hxt";
  int threads = 0;
  int optimize = 1;
  bool verbose = false;
};

// The model whose cost a mesh is predicted for (and whose H(0) --cortex-elements uses).
struct ModelOptions {
  std::string config;                        // simulate's --config TOML; empty = defaults
  double rate = kMeasuredTetStepsPerSecond;  // tet-steps per wall-clock second
};

struct EllipsoidOptions {
  CommonOptions common;
  ModelOptions model;
  std::string axes = "1,1,1";
  double size = 0.0;
  bool graded = false;
  double core_size = 0.0;
  double fine_depth = -1.0;   // < 0: default 4.5 h
  double grade_width = -1.0;  // < 0: default 2.5 (H - h)
};

struct SurfaceOptions {
  CommonOptions common;
  ModelOptions model;
  std::string surface;
  double size = 0.0;
  double cortex_elements = 0.0;
  double feature_angle = 40.0;
  bool graded = false;
  double core_size = 0.0;     // default 4 size (as [mesh.generate] core_size)
  double fine_depth = -1.0;   // default 4.5 size
  double grade_width = -1.0;  // default 2.5 (core - size)
  int subdivide = 0;
  int smooth_taubin = 0;
};

// Peak resident set size of this process, bytes (Linux reports ru_maxrss in KiB).
double peak_rss_bytes() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) * 1024.0;
}

int parse_algorithm(const std::string& name) {
  if (name == "hxt") return 10;
  if (name == "delaunay") return 1;
  throw UsageError("--algorithm: unknown algorithm '" + name + "' (use hxt or delaunay)");
}

MeshFormat parse_output(const CommonOptions& c) {
  const std::string ext = std::filesystem::path(c.out).extension().string();
  if (c.format == "auto") {
    if (ext == ".mesh") return MeshFormat::Netgen;
    if (ext == ".vtu") return MeshFormat::Vtu;
    throw UsageError("-o " + c.out + ": cannot tell the format from the extension '" + ext +
                     "' (use .mesh for Netgen neutral, .vtu for VTK XML, or --format netgen|medit|vtu)");
  }
  if (c.format == "netgen") return MeshFormat::Netgen;
  if (c.format == "medit") return MeshFormat::Medit;
  if (c.format == "vtu") return MeshFormat::Vtu;
  throw UsageError("--format: unknown format '" + c.format + "' (use auto, netgen, medit or vtu)");
}

const char* format_name(MeshFormat f) {
  switch (f) {
    case MeshFormat::Netgen:
      return "Netgen neutral";
    case MeshFormat::Medit:
      return "Medit";
    case MeshFormat::Vtu:
      return "VTU";
    default:
      return "?";
  }
}

void check_common(const CommonOptions& c) {
  if (c.out.empty()) throw UsageError("-o/--output is required");
  check_threads_option(c.threads, "--threads", "OMP_NUM_THREADS / all cores");
  if (c.optimize < 0) throw UsageError(fmt::format("--optimize must be >= 0 (got {})", c.optimize));
}

// "a,b,c" -> three finite positive numbers.
std::array<double, 3> parse_axes(const std::string& text) {
  std::array<double, 3> v{};
  std::stringstream in(text);
  std::string item;
  int n = 0;
  while (std::getline(in, item, ',')) {
    if (n == 3) throw UsageError("--axes: expected three comma-separated semi-axes a,b,c (got '" + text + "')");
    const char* b = item.data();
    const char* e = item.data() + item.size();
    while (b < e && *b == ' ') ++b;
    double x = 0;
    auto [p, ec] = std::from_chars(b, e, x);
    if (ec != std::errc() || p != e)
      throw UsageError("--axes: '" + item + "' is not a number (expected a,b,c, e.g. 1,0.8,0.65)");
    if (!std::isfinite(x) || x <= 0) throw UsageError(fmt::format("--axes: semi-axes must be positive (got {})", item));
    v[static_cast<size_t>(n++)] = x;
  }
  if (n != 3) throw UsageError("--axes: expected three comma-separated semi-axes a,b,c (got '" + text + "')");
  return v;
}

// Refuses, before gmsh starts, a size whose predicted mesh (host/gen/generate.hpp's estimate)
// has more tets than a mesh file may hold (kMaxMeshEntities: the readers refuse more) or needs
// more memory than this process may use (resolve_memory_limit: CORTEXFOLD_MEMORY_LIMIT, else
// the available memory). The suggested size is the one whose estimate meets the bound, exact for
// a uniform mesh (a graded mesh's effective volume changes with h: an approximation there).
void check_predicted_size(const MeshSizeEstimate& e, double h, bool graded, const std::string& what) {
  const auto size_for = [&](double tets) { return std::cbrt(kTetsPerSizeCubed * e.effective_volume / tets); };
  const char* also = graded ? " (or a larger --core-size)" : "";
  const auto max_tets = static_cast<double>(kMaxMeshEntities);
  if (!(e.tets <= max_tets)) {
    throw UsageError(fmt::format(
        "{}: --size {:g} would give about {:.3g} tets ({:g} per size^3 in an effective volume {:.4g}), more than "
        "{:.3g}, the most a mesh file may hold; use --size >= {:.3g}{}",
        what, h, e.tets, kTetsPerSizeCubed, e.effective_volume, max_tets, size_for(max_tets), also));
  }
  const MemoryLimit lim = resolve_memory_limit("");
  if (lim.enforce && e.bytes > static_cast<double>(lim.bytes)) {
    throw DataError("memory", fmt::format("{}: --size {:g} would give about {:.3g} tets, for which gmsh needs about {} "
                                          "({:g} bytes per tet) but {} allows {}; use --size >= {:.3g}{}, a machine "
                                          "with more memory, or set CORTEXFOLD_MEMORY_LIMIT",
                                          what, h, e.tets, format_bytes(static_cast<size64_t>(e.bytes)),
                                          kMeshBytesPerTet, lim.source, format_bytes(lim.bytes),
                                          size_for(static_cast<double>(lim.bytes) / kMeshBytesPerTet), also));
  }
  fmt::print("predicted: about {:.3g} tets, gmsh memory about {}\n", e.tets,
             format_bytes(static_cast<size64_t>(e.bytes)));
}

// Counts, volume, quality; then writes and reports time and memory.
void report_and_write(const TetMesh& mesh, const CommonOptions& c, MeshFormat fmt_out, double reference_volume,
                      const char* reference_label, double mesh_seconds, std::chrono::steady_clock::time_point t_start) {
  const TetSurface surf = extract_surface(mesh);
  const real_t vol = total_tet_volume(mesh);
  fmt::print("nodes: {}  tetrahedra: {}\n", mesh.num_nodes(), mesh.num_tets());
  fmt::print("surface: {} vertices, {} triangles, mean edge {:.5g}\n", surf.surface.num_vertices(),
             surf.surface.num_faces(), mean_edge_length(surf.surface));
  fmt::print("volume: {:.10g} ({} {:.10g}, relative difference {:+.3e})\n", vol, reference_label, reference_volume,
             (vol - reference_volume) / reference_volume);
  const MeshQuality q = compute_mesh_quality(mesh);
  fmt::print(
      "quality: min dihedral {:.3f} deg, radius ratio min {:.4f} mean {:.4f}, min altitude {:.4g}, "
      "mean edge {:.4g}\n",
      q.min_dihedral_deg, q.min_radius_ratio, q.mean_radius_ratio, q.min_altitude, q.mean_edge);
  fmt::print("radius-ratio histogram (0..1 in 10 bins): {}\n", fmt::join(q.radius_ratio_hist, " "));
  write_tet_mesh(mesh, c.out, fmt_out);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const double rss_mb = peak_rss_bytes() / (1024.0 * 1024.0);
  fmt::print("wrote: {} ({})\n", c.out, format_name(fmt_out));
  fmt::print("time: meshing {:.3f} s, total {:.3f} s; peak RSS {:.1f} MiB\n", mesh_seconds, total, rss_mb);
  fmt::print(
      "PERFORMANCE mesh_seconds={:.3f} total_seconds={:.3f} tets={} tets_per_second={:.4g} peak_rss_mib={:.1f}\n",
      mesh_seconds, total, mesh.num_tets(), mesh.num_tets() / std::max(mesh_seconds, 1e-9), rss_mb);
}

SimConfig load_model(const ModelOptions& m) {
  if (!std::isfinite(m.rate) || m.rate <= 0)
    throw UsageError(fmt::format("--rate must be a positive number of tet-steps per second (got {})", m.rate));
  SimConfig cfg;
  if (!m.config.empty()) apply_toml_config(m.config, cfg);
  return cfg;
}

// The mesh as `simulate` would see it: normalised (normalize_mesh), mesh spacing a estimated
// from its surface as host/sim does ((mean + min surface edge) / 2, model.md 2) unless the
// config fixes mechanics.a, dt from a (SolverParams::time_step), and the cost of a run to t = 1.
void report_run_cost(const TetMesh& mesh, const TetSurface& surf, const SimConfig& cfg, double rate) {
  const Normalization norm = compute_normalization(mesh.nodes);
  SolverParams p = cfg.solver;
  const double a = p.a > 0 ? p.a : estimate_spacing(surf.surface) / norm.scale;
  p.a = a;
  const double H0 = cfg.solver.growth.H(0.0);
  const RunCostPrediction cost = predict_run_cost(static_cast<double>(mesh.num_tets()), p.time_step(), 1.0, rate);
  fmt::print(
      "model: normalisation scale {:.6g} input units per normalised unit; spacing a = {:.5g} normalised "
      "({:.5g} input units{}); H(0) = {:g} normalised ({:.5g} input units) = {:.3g} a = {:.3g} mean surface "
      "edges\n",
      norm.scale, a, a * norm.scale, cfg.solver.a > 0 ? ", from the config" : ", estimated as simulate does", H0,
      H0 * norm.scale, H0 / a, H0 * norm.scale / mean_edge_length(surf.surface));
  fmt::print(
      "predicted run to t = 1: dt = {:.4g}, {} steps, {:.4g} tet-steps, about {:.4g} s ({}) at {:.3g} tet-steps/s "
      "(--rate; default measured on a 2-core AMD EPYC, AVX2, 2 threads)\n",
      cost.dt, cost.steps, cost.tet_steps, cost.seconds, Progress::format_duration(cost.seconds), rate);
}

void run_ellipsoid(const EllipsoidOptions& o, const CLI::App& sub) {
  const auto t0 = std::chrono::steady_clock::now();
  check_common(o.common);
  const auto axes = parse_axes(o.axes);
  EllipsoidSpec spec;
  spec.a = axes[0];
  spec.b = axes[1];
  spec.c = axes[2];
  if (!std::isfinite(o.size) || o.size <= 0) throw UsageError(fmt::format("--size must be positive (got {})", o.size));
  const double smallest = std::min({spec.a, spec.b, spec.c});
  if (o.size > smallest)
    throw UsageError(fmt::format("--size {} is larger than the smallest semi-axis {} (use at most {:.3g})", o.size,
                                 smallest, smallest / 4));
  spec.h = o.size;
  spec.algorithm3d = parse_algorithm(o.common.algorithm);
  spec.threads = o.common.threads;
  spec.optimize = o.common.optimize;
  spec.verbose = o.common.verbose;
  const bool grading_given = sub.count("--core-size") + sub.count("--fine-depth") + sub.count("--grade-width") > 0;
  if (grading_given && !o.graded) throw UsageError("--core-size/--fine-depth/--grade-width need --graded");
  if (o.graded) {
    if (sub.count("--core-size") == 0) throw UsageError("--graded needs --core-size H (edge length in the core)");
    if (!std::isfinite(o.core_size) || o.core_size <= o.size)
      throw UsageError(fmt::format("--core-size {} must be larger than --size {}", o.core_size, o.size));
    spec.h_core = o.core_size;
    spec.fine_depth = sub.count("--fine-depth") ? o.fine_depth : 4.5 * o.size;
    spec.grade_width = sub.count("--grade-width") ? o.grade_width : 2.5 * (o.core_size - o.size);
    if (!std::isfinite(spec.fine_depth) || spec.fine_depth < 0)
      throw UsageError(fmt::format("--fine-depth must be >= 0 (got {})", spec.fine_depth));
    if (!std::isfinite(spec.grade_width) || spec.grade_width <= 0)
      throw UsageError(fmt::format("--grade-width must be > 0 (got {})", spec.grade_width));
  }
  const MeshFormat fmt_out = parse_output(o.common);
  const SimConfig cfg = load_model(o.model);
  check_output_paths({{o.common.out, "-o", ""}}, {});

  fmt::print("mesh: ellipsoid semi-axes {:g}, {:g}, {:g}; size {:g}", spec.a, spec.b, spec.c, spec.h);
  if (o.graded)
    fmt::print(" at the surface, graded to {:g} beyond depth {:g} + {:g}", spec.h_core, spec.fine_depth,
               spec.grade_width);
  fmt::print("; algorithm {}; threads {}\n", o.common.algorithm,
             spec.threads > 0 ? std::to_string(spec.threads) : std::string("default"));
  check_predicted_size(estimate_ellipsoid_mesh(spec), spec.h, o.graded, "mesh ellipsoid");
  std::fflush(stdout);
  const auto tm = std::chrono::steady_clock::now();
  const TetMesh mesh = generate_ellipsoid(spec);
  const double mesh_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tm).count();
  report_and_write(mesh, o.common, fmt_out, 4.0 / 3.0 * std::numbers::pi * spec.a * spec.b * spec.c,
                   "analytic 4/3 pi abc", mesh_seconds, t0);
  report_run_cost(mesh, extract_surface(mesh), cfg, o.model.rate);
}

// Enclosed-volume change in per cent.
double percent_change(double v, double ref) { return 100.0 * (v - ref) / ref; }

void print_bend(const char* what, const SurfaceMesh& s) {
  const BendAngleStats b = bend_angles(s);
  fmt::print(
      "{}: {} vertices, {} triangles; bend angle between adjacent triangles max {:.2f} deg, 99th percentile "
      "{:.2f}, mean {:.2f}\n",
      what, s.num_vertices(), s.num_faces(), b.max_deg, b.p99_deg, b.mean_deg);
}

void run_from_surface(const SurfaceOptions& o, const CLI::App& sub) {
  const auto t0 = std::chrono::steady_clock::now();
  check_common(o.common);
  const bool by_elements = sub.count("--cortex-elements") > 0;
  if (by_elements && sub.count("--size") > 0)
    throw UsageError("--size and --cortex-elements both set the surface edge length: give one");
  if (by_elements && (!std::isfinite(o.cortex_elements) || o.cortex_elements <= 0))
    throw UsageError(
        fmt::format("--cortex-elements must be a positive number of elements across H(0) (got {}; "
                    "1.5 is the resolution at which the default ellipsoid folds)",
                    o.cortex_elements));
  if (!std::isfinite(o.size) || o.size < 0)
    throw UsageError(fmt::format("--size must be >= 0 (got {}; 0 keeps the surface triangles)", o.size));
  if (!std::isfinite(o.feature_angle) || o.feature_angle <= 0 || o.feature_angle > 180)
    throw UsageError(fmt::format("--feature-angle must be in (0, 180] degrees (got {})", o.feature_angle));
  if (o.subdivide < 0 || o.subdivide > 6)
    throw UsageError(
        fmt::format("--subdivide must be 0..6 Loop levels (got {}; each level has 4x the triangles)", o.subdivide));
  if (o.smooth_taubin < 0 || o.smooth_taubin > 100000)
    throw UsageError(fmt::format("--smooth-taubin must be 0..100000 iterations (got {})", o.smooth_taubin));
  const bool grading_given = sub.count("--core-size") + sub.count("--fine-depth") + sub.count("--grade-width") > 0;
  if (grading_given && !o.graded) throw UsageError("--core-size/--fine-depth/--grade-width need --graded");
  if (o.graded && !by_elements && !(o.size > 0))
    throw UsageError("--graded needs a surface edge length: --size h > 0 or --cortex-elements N");
  for (const auto& [name, v] : {std::pair{"--core-size", o.core_size}, std::pair{"--fine-depth", o.fine_depth},
                                std::pair{"--grade-width", o.grade_width}})
    if (sub.count(name) && (!std::isfinite(v) || v < 0))
      throw UsageError(fmt::format("{} must be a finite length >= 0 (got {})", name, v));
  if (sub.count("--grade-width") && !(o.grade_width > 0))
    throw UsageError(fmt::format("--grade-width must be > 0 (got {})", o.grade_width));
  SurfaceMeshingOptions opt;
  opt.feature_angle_deg = o.feature_angle;
  opt.algorithm3d = parse_algorithm(o.common.algorithm);
  opt.threads = o.common.threads;
  opt.optimize = o.common.optimize;
  opt.verbose = o.common.verbose;
  const MeshFormat fmt_out = parse_output(o.common);
  const SimConfig cfg = load_model(o.model);
  if (!std::filesystem::exists(o.surface)) throw IoError(o.surface + ": no such file");
  check_output_paths({{o.common.out, "-o", ""}}, {{o.surface, "surface", ""}});

  const SurfaceMesh input = read_surface(o.surface);
  SurfaceMesh s = input;
  // Only a surface that mesh_surface_interior accepts is measured and prepared here; the others
  // get its messages (below).
  const bool closed = input.num_vertices() >= 4 && input.num_faces() >= 4 && input.V.allFinite() &&
                      check_closed_oriented_manifold(input).empty();
  const double v_input = closed ? enclosed_volume(input) : 0.0;
  const bool meshable = closed && v_input > 0;
  if (meshable) print_bend("input surface", input);
  if (meshable && (o.subdivide > 0 || o.smooth_taubin > 0)) {
    const auto tp = std::chrono::steady_clock::now();
    if (o.subdivide > 0) {
      const double before = enclosed_volume(s);
      s = loop_subdivide(s, o.subdivide);
      fmt::print("prepare: {} Loop subdivision level(s): enclosed volume {:+.3f} %\n", o.subdivide,
                 percent_change(enclosed_volume(s), before));
    }
    if (o.smooth_taubin > 0) {
      const double before = enclosed_volume(s);
      s = taubin_smooth(s, o.smooth_taubin);
      fmt::print("prepare: {} Taubin iterations (lambda 0.5, mu -0.53): enclosed volume {:+.3f} %\n", o.smooth_taubin,
                 percent_change(enclosed_volume(s), before));
    }
    print_bend("prepared surface", s);
    fmt::print("prepare: enclosed volume {:.8g} -> {:.8g} ({:+.3f} % of the input's), {:.3f} s\n", v_input,
               enclosed_volume(s), percent_change(enclosed_volume(s), v_input),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - tp).count());
  }

  double h = o.size;
  const double scale = meshable && enclosed_volume(s) > 0 ? predicted_normalization_scale(s) : 1.0;
  const double H0 = cfg.solver.growth.H(0.0);
  if (by_elements) {
    h = cortex_edge_size(H0, o.cortex_elements, scale);
    fmt::print(
        "size: --cortex-elements {:g}: H(0) = {:g} normalised x scale {:.6g} = {:.5g} input units; surface "
        "edge H/{:g} = {:.5g} input units = {:.5g} normalised\n",
        o.cortex_elements, H0, scale, H0 * scale, o.cortex_elements, h, h / scale);
  } else if (h > 0) {
    fmt::print("size: surface edge {:.5g} input units = {:.5g} normalised = H(0)/{:.3g} (scale {:.6g})\n", h, h / scale,
               H0 * scale / h, scale);
  }
  opt.h = h;
  if (o.graded) {
    opt.h_core = sub.count("--core-size") ? o.core_size : 4 * h;
    if (!(opt.h_core > h))
      throw UsageError(fmt::format("--core-size {:g} must be larger than the surface edge {:g}", opt.h_core, h));
    opt.fine_depth = sub.count("--fine-depth") ? o.fine_depth : 4.5 * h;
    opt.grade_width = sub.count("--grade-width") ? o.grade_width : 2.5 * (opt.h_core - h);
    fmt::print(
        "graded: edge {:.5g} within depth {:.5g}, growing to {:.5g} by depth {:.5g} (input units; "
        "normalised {:.5g}, {:.5g}, {:.5g}, {:.5g})\n",
        h, opt.fine_depth, opt.h_core, opt.fine_depth + opt.grade_width, h / scale, opt.fine_depth / scale,
        opt.h_core / scale, (opt.fine_depth + opt.grade_width) / scale);
  }
  fmt::print("mesh: interior of {} ({} vertices, {} triangles); {}; algorithm {}\n", o.surface, s.num_vertices(),
             s.num_faces(),
             h > 0 ? fmt::format("surface remeshed at size {:.5g}{}", h, o.graded ? ", graded" : "")
                   : std::string("surface triangles kept"),
             o.common.algorithm);
  if (h > 0 && meshable)
    check_predicted_size(estimate_surface_mesh(std::abs(enclosed_volume(s)), surface_area(s), opt), h, o.graded,
                         o.surface);
  std::fflush(stdout);
  const auto tm = std::chrono::steady_clock::now();
  const TetMesh mesh = mesh_surface_interior(s, opt);
  const double mesh_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tm).count();
  report_and_write(mesh, o.common, fmt_out, v_input, "enclosed by the input surface", mesh_seconds, t0);
  // The surface's unit, recorded where the mesh format can carry it (host/io/mesh_io_units.hpp).
  if (const std::string units = input_length_units(o.surface); units != "unknown") {
    if (record_mesh_units(o.common.out, fmt_out, units))
      fmt::print("units: {} (of {}) recorded in {}; simulate takes it as --input-units\n", units, o.surface,
                 o.common.out);
    else
      fmt::print(
          "units: {} (of {}); a {} file cannot record it: give `cortexfold simulate {} --input-units {}`, or "
          "write --format medit or .vtu, which record it\n",
          units, o.surface, format_name(fmt_out), o.common.out, units);
  }
  const TetSurface out_surf = extract_surface(mesh);
  print_bend("tet-mesh surface (t = 0)", out_surf.surface);
  report_run_cost(mesh, out_surf, cfg, o.model.rate);
}

void add_common(CLI::App* sub, CommonOptions& c) {
  sub->add_option("-o,--out,--output", c.out, "output tet mesh (.mesh Netgen neutral, .vtu)")->required();
  sub->add_option("--format", c.format, "auto (from the extension), netgen, medit or vtu")->capture_default_str();
  sub->add_option("--algorithm", c.algorithm, "gmsh 3-D algorithm: hxt (parallel) or delaunay")->capture_default_str();
  sub->add_option("--threads", c.threads, "gmsh threads (0 = OMP_NUM_THREADS / all cores)")->capture_default_str();
  sub->add_option("--optimize", c.optimize, "gmsh Mesh.Optimize passes (0 = none)")->capture_default_str();
}

void add_model(CLI::App* sub, ModelOptions& m) {
  sub->add_option("--config", m.config, "model TOML (as simulate's) for H(0), a and dt; default: the default model");
  sub->add_option("--rate", m.rate, "tet-steps per second for the predicted run time")->capture_default_str();
}

}  // namespace

void register_mesh(CLI::App& app) {
  auto* mesh = app.add_subcommand("mesh",
                                  "Generate a tetrahedral mesh with gmsh (ellipsoid, or the interior of a "
                                  "closed surface)");
  mesh->require_subcommand(1);

  auto eo = std::make_shared<EllipsoidOptions>();
  auto* ell = mesh->add_subcommand("ellipsoid", "Ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 <= 1, uniform or graded");
  ell->add_option("--axes", eo->axes, "semi-axes a,b,c along x,y,z")->required();
  ell->add_option("--size", eo->size, "target edge length (at the surface when --graded)")->required();
  ell->add_flag("--graded", eo->graded, "coarsen away from the surface (gmsh Distance + Threshold fields)");
  ell->add_option("--core-size", eo->core_size, "--graded: edge length in the core");
  ell->add_option("--fine-depth", eo->fine_depth, "--graded: depth kept at --size (default 4.5 x size)");
  ell->add_option("--grade-width", eo->grade_width,
                  "--graded: depth over which the size grows linearly to --core-size (default 2.5 x (core - size))");
  add_common(ell, eo->common);
  add_model(ell, eo->model);
  ell->callback([eo, ell] {
    eo->common.verbose = log::show_debug();  // -v/--verbose: gmsh's log too
    run_ellipsoid(*eo, *ell);
  });

  auto so = std::make_shared<SurfaceOptions>();
  auto* fs = mesh->add_subcommand("from-surface", "Tetrahedralise the volume inside a closed triangle surface");
  fs->add_option("surface", so->surface, "closed surface (.off .stl .ply .gii, or the surface of a tet mesh file)")
      ->required();
  fs->add_option("--size", so->size,
                 "target edge length; 0 keeps the surface triangles and sizes the interior from them")
      ->capture_default_str();
  fs->add_option("--cortex-elements", so->cortex_elements,
                 "instead of --size: surface edge = H(0) / N, H(0) of the model (--config) in this surface's units");
  fs->add_option("--feature-angle", so->feature_angle,
                 "with --size > 0: angle (degrees) above which an edge splits the surface into patches")
      ->capture_default_str();
  fs->add_flag("--graded", so->graded, "coarsen away from the surface (gmsh Distance + Threshold fields)");
  fs->add_option("--core-size", so->core_size, "--graded: edge length in the core (default 4 x size)");
  fs->add_option("--fine-depth", so->fine_depth, "--graded: depth kept at the surface size (default 4.5 x size)");
  fs->add_option("--grade-width", so->grade_width,
                 "--graded: depth over which the size grows linearly to --core-size (default 2.5 x (core - size))");
  fs->add_option("--subdivide", so->subdivide, "Loop-subdivide the input surface K times before meshing")
      ->capture_default_str();
  fs->add_option("--smooth-taubin", so->smooth_taubin,
                 "Taubin lambda|mu smoothing (0.5, -0.53) of the input surface, ITER iterations, after --subdivide")
      ->capture_default_str();
  add_common(fs, so->common);
  add_model(fs, so->model);
  fs->callback([so, fs] {
    so->common.verbose = log::show_debug();  // -v/--verbose: gmsh's log too
    run_from_surface(*so, *fs);
  });
}

}  // namespace cf::cli
