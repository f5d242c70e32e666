// `cortexfold mesh`: tet-mesh generation with gmsh.
//   cortexfold mesh ellipsoid --axes a,b,c --size h [--graded --core-size H [--fine-depth d]
//                             [--grade-width w]] [--algorithm hxt|delaunay] [--threads N] -o out
//   cortexfold mesh from-surface SURFACE [--size h] [--algorithm ...] [--threads N] -o out
// Output format from the extension (.mesh = Netgen neutral, .vtu = VTU) or --format
// (netgen|medit|vtu). Prints counts, volume, quality, wall time and peak RSS, and a greppable
// "PERFORMANCE" line.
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
#include "host/gen/generate.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/surface_io.hpp"
#include "host/mesh/quality.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "host/sim/run.hpp"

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

struct EllipsoidOptions {
  CommonOptions common;
  std::string axes = "1,1,1";
  double size = 0.0;
  bool graded = false;
  double core_size = 0.0;
  double fine_depth = -1.0;   // < 0: default 4.5 h
  double grade_width = -1.0;  // < 0: default 2.5 (H - h)
};

struct SurfaceOptions {
  CommonOptions common;
  std::string surface;
  double size = 0.0;
  double feature_angle = 40.0;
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
  if (c.threads < 0) throw UsageError(fmt::format("--threads must be >= 0 (got {})", c.threads));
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
  check_writable(o.common.out);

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
}

void run_from_surface(const SurfaceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  check_common(o.common);
  if (!std::isfinite(o.size) || o.size < 0)
    throw UsageError(fmt::format("--size must be >= 0 (got {}; 0 keeps the surface triangles)", o.size));
  if (!std::isfinite(o.feature_angle) || o.feature_angle <= 0 || o.feature_angle > 180)
    throw UsageError(fmt::format("--feature-angle must be in (0, 180] degrees (got {})", o.feature_angle));
  SurfaceMeshingOptions opt;
  opt.h = o.size;
  opt.feature_angle_deg = o.feature_angle;
  opt.algorithm3d = parse_algorithm(o.common.algorithm);
  opt.threads = o.common.threads;
  opt.optimize = o.common.optimize;
  opt.verbose = o.common.verbose;
  const MeshFormat fmt_out = parse_output(o.common);
  if (!std::filesystem::exists(o.surface)) throw IoError(o.surface + ": no such file");
  check_writable(o.common.out);

  const SurfaceMesh s = read_surface(o.surface);
  fmt::print("mesh: interior of {} ({} vertices, {} triangles); {}; algorithm {}\n", o.surface, s.num_vertices(),
             s.num_faces(),
             o.size > 0 ? fmt::format("surface remeshed at size {}", o.size) : std::string("surface triangles kept"),
             o.common.algorithm);
  if (o.size > 0) {
    check_predicted_size(estimate_surface_mesh(std::abs(enclosed_volume(s)), surface_area(s), o.size), o.size, false,
                         o.surface);
  }
  std::fflush(stdout);
  const auto tm = std::chrono::steady_clock::now();
  const TetMesh mesh = mesh_surface_interior(s, opt);
  const double mesh_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tm).count();
  const double ref = enclosed_volume(s);
  report_and_write(mesh, o.common, fmt_out, ref, "enclosed by the input surface", mesh_seconds, t0);
}

void add_common(CLI::App* sub, CommonOptions& c) {
  sub->add_option("-o,--out,--output", c.out, "output tet mesh (.mesh Netgen neutral, .vtu)")->required();
  sub->add_option("--format", c.format, "auto (from the extension), netgen, medit or vtu")->capture_default_str();
  sub->add_option("--algorithm", c.algorithm, "gmsh 3-D algorithm: hxt (parallel) or delaunay")->capture_default_str();
  sub->add_option("--threads", c.threads, "gmsh threads (0 = OMP_NUM_THREADS / all cores)")->capture_default_str();
  sub->add_option("--optimize", c.optimize, "gmsh Mesh.Optimize passes (0 = none)")->capture_default_str();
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
  fs->add_option("--feature-angle", so->feature_angle,
                 "with --size > 0: angle (degrees) above which an edge splits the surface into patches")
      ->capture_default_str();
  add_common(fs, so->common);
  fs->callback([so] {
    so->common.verbose = log::show_debug();  // -v/--verbose: gmsh's log too
    run_from_surface(*so);
  });
}

}  // namespace cf::cli
