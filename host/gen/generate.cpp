// Volume-mesh generation with the gmsh 4.8 C++ API (see generate.hpp).
//
// gmsh reports errors by throwing std::string (General.AbortOnError = 2, set by
// gmsh::initialize); every gmsh call here runs inside a try block that turns those into
// cf::NumericalError (ellipsoid) or cf::DataError (user surface).
#include "host/gen/generate.hpp"

#include <fmt/format.h>
#include <gmsh.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <numbers>
#include <sstream>
#include <vector>

#include "host/core/error.hpp"

namespace cf {
namespace {

constexpr int kGmshTet4 = 4;  // MSH element type of the 4-node tetrahedron
constexpr int kGmshTri3 = 2;  // 3-node triangle

std::mutex& gmsh_mutex() {
  static std::mutex m;
  return m;
}

// One gmsh::initialize/finalize pair, serialised by a process-wide mutex (gmsh is a global
// singleton). Terminal output off unless verbose; the logger keeps messages for errors.
// gmsh applies General.NumThreads with omp_set_num_threads(), which changes the thread count of
// the whole process (its default, 1, made every simulation after a generated mesh - e.g. all
// members of `cortexfold study` - run on one thread); the session restores the caller's count.
class GmshSession {
 public:
  GmshSession(bool verbose, int threads) : lock_(gmsh_mutex()), saved_threads_(omp_get_max_threads()) {
    gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
    gmsh::option::setNumber("General.Terminal", verbose ? 1 : 0);
    gmsh::option::setNumber("General.NumThreads", threads);
    gmsh::logger::start();
  }
  ~GmshSession() {
    try {
      gmsh::logger::stop();
      gmsh::finalize();
    } catch (...) {  // finalize must not throw out of a destructor
    }
    omp_set_num_threads(saved_threads_);
  }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

 private:
  std::unique_lock<std::mutex> lock_;
  int saved_threads_;
};

// HXT's boundary recovery (a TetGen derivative) prints its "PLC Error: ... intersect at point
// (x,y,z)" diagnostics with printf, ignoring General.Terminal. While active, this redirects the
// process's stdout and stderr file descriptors into a temporary file so a quiet run stays
// quiet, and hands the text back so error messages can quote it.
class OutputCapture {
 public:
  explicit OutputCapture(bool active) {
    if (!active) return;
    std::fflush(stdout);
    std::fflush(stderr);
    file_ = std::tmpfile();
    if (!file_) return;  // cannot capture: let the output through
    saved_out_ = ::dup(STDOUT_FILENO);
    saved_err_ = ::dup(STDERR_FILENO);
    if (saved_out_ < 0 || saved_err_ < 0) {
      close_saved();
      std::fclose(file_);
      file_ = nullptr;
      return;
    }
    ::dup2(::fileno(file_), STDOUT_FILENO);
    ::dup2(::fileno(file_), STDERR_FILENO);
  }
  ~OutputCapture() { release(); }
  OutputCapture(const OutputCapture&) = delete;
  OutputCapture& operator=(const OutputCapture&) = delete;

  /// Restores stdout/stderr and returns what was written meanwhile (empty if inactive).
  std::string release() {
    if (!file_) return {};
    std::fflush(stdout);
    std::fflush(stderr);
    ::dup2(saved_out_, STDOUT_FILENO);
    ::dup2(saved_err_, STDERR_FILENO);
    close_saved();
    std::string text;
    std::rewind(file_);
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, file_)) > 0 && text.size() < (1u << 20)) text.append(buf, n);
    std::fclose(file_);
    file_ = nullptr;
    return text;
  }

 private:
  void close_saved() {
    if (saved_out_ >= 0) ::close(saved_out_);
    if (saved_err_ >= 0) ::close(saved_err_);
    saved_out_ = saved_err_ = -1;
  }
  std::FILE* file_ = nullptr;
  int saved_out_ = -1, saved_err_ = -1;
};

// First line of `text` containing `key` (trimmed), or "".
std::string line_with(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(key) != std::string::npos) {
      const auto b = line.find_first_not_of(" \t");
      return b == std::string::npos ? std::string() : line.substr(b);
    }
  }
  return {};
}

// The error lines gmsh logged, joined ("; "), for messages.
std::string logged_errors() {
  std::vector<std::string> log;
  try {
    gmsh::logger::get(log);
  } catch (...) {
    return {};
  }
  std::string out;
  for (const auto& l : log) {
    if (l.rfind("Error", 0) == 0) {
      if (!out.empty()) out += "; ";
      out += l;
    }
  }
  return out;
}

// Applies the sizing options common to both generators.
void set_mesh_options(int algorithm3d, int optimize, unsigned seed) {
  gmsh::option::setNumber("Mesh.Algorithm3D", algorithm3d);
  gmsh::option::setNumber("Mesh.Optimize", optimize);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
  if (seed != 0) gmsh::option::setNumber("Mesh.RandomSeed", static_cast<double>(seed));
}

// Copies gmsh's linear tets out of the current model: nodes referenced by at least one tet,
// renumbered 0.. in increasing gmsh tag order; tets in gmsh's order. `surface_triangles` gets
// the number of 3-node triangles of gmsh's surface mesh. Call inside a try block.
TetMesh take_tets_from_gmsh(const std::string& source, size_t& surface_triangles) {
  {
    std::vector<std::size_t> tri_tags, tri_nodes;
    gmsh::model::mesh::getElementsByType(kGmshTri3, tri_tags, tri_nodes);
    surface_triangles = tri_tags.size();
  }
  std::vector<int> types;
  gmsh::model::mesh::getElementTypes(types, 3);
  for (int t : types) {
    if (t != kGmshTet4) {
      throw NumericalError(source + ": gmsh produced 3-D elements of MSH type " + std::to_string(t) +
                           " (only 4-node tetrahedra are supported); use --algorithm hxt or delaunay");
    }
  }
  std::vector<std::size_t> elem_tags, elem_nodes;
  gmsh::model::mesh::getElementsByType(kGmshTet4, elem_tags, elem_nodes);
  std::vector<std::size_t> node_tags;
  std::vector<double> coord, param;
  gmsh::model::mesh::getNodes(node_tags, coord, param, -1, -1, /*includeBoundary=*/false,
                              /*returnParametricCoord=*/false);
  elem_tags.clear();
  elem_tags.shrink_to_fit();

  const size_t nt = elem_nodes.size() / 4;
  if (nt == 0) throw NumericalError(source + ": gmsh produced no tetrahedra");
  if (nt > static_cast<size_t>(std::numeric_limits<index_t>::max()) ||
      node_tags.size() > static_cast<size_t>(std::numeric_limits<index_t>::max())) {
    throw NumericalError(source + ": gmsh produced " + std::to_string(nt) +
                         " tetrahedra, more than 32-bit indices hold; use a larger element size");
  }
  std::size_t max_tag = 0;
  for (std::size_t t : node_tags) max_tag = std::max(max_tag, t);
  // tag -> position in node_tags (coordinates), and tag -> new index.
  std::vector<index_t> pos(max_tag + 1, kInvalidIndex), renum(max_tag + 1, kInvalidIndex);
  for (size_t i = 0; i < node_tags.size(); ++i) pos[node_tags[i]] = static_cast<index_t>(i);
  std::vector<char> used(max_tag + 1, 0);
  for (std::size_t t : elem_nodes) {
    if (t > max_tag || pos[t] == kInvalidIndex)
      throw NumericalError(source + ": gmsh tet refers to unknown node tag " + std::to_string(t));
    used[t] = 1;
  }
  // gmsh 4.8.4's HXT with more than one thread sometimes emits two nodes with bit-identical
  // coordinates (different tags), each used by part of the tets around that point, which leaves
  // an internal crack (measured: 0-3 such pairs per 1.3e5-tet sphere at 2 threads). Merge exact
  // duplicates onto the smallest tag (deterministic; exact comparison, no tolerance).
  std::vector<std::size_t> alias(max_tag + 1);
  for (std::size_t t = 0; t <= max_tag; ++t) alias[t] = t;
  {
    std::vector<std::size_t> order;
    for (std::size_t t = 0; t <= max_tag; ++t)
      if (used[t]) order.push_back(t);
    const auto xyz = [&](std::size_t t) {
      const size_t p = static_cast<size_t>(pos[t]);
      return std::array<double, 3>{coord[3 * p], coord[3 * p + 1], coord[3 * p + 2]};
    };
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      const auto a = xyz(x), b = xyz(y);
      return a != b ? a < b : x < y;
    });
    for (size_t i = 1; i < order.size(); ++i)
      if (xyz(order[i]) == xyz(order[i - 1])) alias[order[i]] = alias[order[i - 1]];
  }
  for (std::size_t t = 0; t <= max_tag; ++t)
    if (alias[t] != t) used[t] = 0;
  index_t nn = 0;
  for (std::size_t t = 0; t <= max_tag; ++t)
    if (used[t]) renum[t] = nn++;
  for (std::size_t t = 0; t <= max_tag; ++t)
    if (alias[t] != t) renum[t] = renum[alias[t]];

  TetMesh mesh;
  mesh.source = source;
  mesh.nodes.resize(nn, 3);
  for (std::size_t t = 0; t <= max_tag; ++t) {
    if (!used[t]) continue;
    const size_t p = static_cast<size_t>(pos[t]);
    for (int k = 0; k < 3; ++k) mesh.nodes(renum[t], k) = coord[3 * p + k];
  }
  mesh.tets.resize(static_cast<Eigen::Index>(nt), 4);
  for (size_t e = 0; e < nt; ++e)
    for (int k = 0; k < 4; ++k) mesh.tets(static_cast<Eigen::Index>(e), k) = renum[elem_nodes[4 * e + k]];
  mesh.tet_domain.assign(nt, 1);
  mesh.reset_input_ids();
  return mesh;
}

// Validates a gmsh result and checks that its boundary is exactly gmsh's surface mesh (a tet
// missing inside, or an unmerged duplicate node, shows up as extra boundary faces).
void validate_generated(TetMesh& mesh, size_t surface_triangles) {
  validate_tet_mesh(mesh);
  std::string problem;
  try {
    const TetSurface surf = extract_surface(mesh);
    if (static_cast<size_t>(surf.surface.num_faces()) != surface_triangles)
      problem = fmt::format("its boundary has {} faces but gmsh's surface mesh has {} triangles",
                            surf.surface.num_faces(), surface_triangles);
  } catch (const DataError& e) {
    problem = e.what();
  }
  if (!problem.empty())
    throw NumericalError(mesh.source + ": gmsh returned a tet mesh with internal cracks (" + problem +
                         "); rerun with one thread (--threads 1) or --algorithm delaunay");
}

}  // namespace

void check_ellipsoid_spec(const EllipsoidSpec& s) {
  const auto bad = [](const std::string& what) { throw UsageError("ellipsoid: " + what); };
  for (const auto& [name, v] : {std::pair{"a", s.a}, std::pair{"b", s.b}, std::pair{"c", s.c}}) {
    if (!std::isfinite(v) || v <= 0) bad(fmt::format("semi-axis {} must be positive and finite (got {})", name, v));
  }
  const double smallest = std::min({s.a, s.b, s.c});
  if (!std::isfinite(s.h) || s.h <= 0) bad(fmt::format("element size h must be positive (got {})", s.h));
  if (s.h > smallest)
    bad(fmt::format("element size h = {} is larger than the smallest semi-axis {}; use h <= {}", s.h, smallest,
                    smallest / 4));
  if (!std::isfinite(s.h_core)) bad("core size h_core must be finite");
  if (s.h_core > s.h) {
    if (!std::isfinite(s.fine_depth) || s.fine_depth < 0)
      bad(fmt::format("graded mesh: fine_depth must be >= 0 (got {})", s.fine_depth));
    if (!std::isfinite(s.grade_width) || s.grade_width <= 0)
      bad(fmt::format("graded mesh: grade_width must be > 0 (got {})", s.grade_width));
  }
  if (s.algorithm3d != 10 && s.algorithm3d != 1)
    bad(fmt::format("unknown 3-D algorithm {} (use 10 = HXT or 1 = Delaunay)", s.algorithm3d));
  if (s.threads < 0) bad(fmt::format("threads must be >= 0 (got {})", s.threads));
  if (s.optimize < 0) bad(fmt::format("optimize must be >= 0 (got {})", s.optimize));
}

MeshSizeEstimate estimate_ellipsoid_mesh(const EllipsoidSpec& s) {
  const double smallest = std::min({s.a, s.b, s.c});
  const auto inner_volume = [&](double t) {  // volume deeper than t below the surface
    return t >= smallest ? 0.0 : 4.0 / 3.0 * std::numbers::pi * (s.a - t) * (s.b - t) * (s.c - t);
  };
  const bool graded = s.h_core > s.h;
  double veff = inner_volume(0);
  if (graded) {
    // Midpoint rule over depth: each layer [t0, t1] weighted by (h / h(t))^3.
    const auto size_at = [&](double t) {
      if (t <= s.fine_depth) return s.h;
      if (t >= s.fine_depth + s.grade_width) return s.h_core;
      return s.h + (s.h_core - s.h) * (t - s.fine_depth) / s.grade_width;
    };
    constexpr int kLayers = 2000;
    veff = 0;
    for (int i = 0; i < kLayers; ++i) {
      const double t0 = smallest * i / kLayers, t1 = smallest * (i + 1) / kLayers;
      const double r = s.h / size_at(0.5 * (t0 + t1));
      veff += (inner_volume(t0) - inner_volume(t1)) * r * r * r;
    }
  }
  // Knud Thomsen's approximation of the ellipsoid's area (within 1.1 %).
  constexpr double p = 1.6075;
  const double area = 4 * std::numbers::pi *
                      std::pow((std::pow(s.a * s.b, p) + std::pow(s.a * s.c, p) + std::pow(s.b * s.c, p)) / 3, 1 / p);
  MeshSizeEstimate e;
  e.effective_volume = veff;
  e.tets = kTetsPerSizeCubed * veff / (s.h * s.h * s.h);
  e.bytes = kMeshBytesPerTet * e.tets;
  e.surface_triangles = 2.3 * area / (s.h * s.h);
  return e;
}

MeshSizeEstimate estimate_surface_mesh(double volume, double area, double h) {
  MeshSizeEstimate e;
  e.effective_volume = volume;
  e.tets = kTetsPerSizeCubed * volume / (h * h * h);
  e.bytes = kMeshBytesPerTet * e.tets;
  e.surface_triangles = 2.3 * area / (h * h);
  return e;
}

MeshSizeEstimate estimate_surface_mesh(double volume, double area, const SurfaceMeshingOptions& opt) {
  MeshSizeEstimate e = estimate_surface_mesh(volume, area, opt.h);
  if (!(opt.h > 0 && opt.h_core > opt.h)) return e;
  // The region deeper than t below the surface approximated as V (1 - t/R)^3 with R = 3V/A
  // (exact for a sphere); layers weighted by (h / h(t))^3 as in estimate_ellipsoid_mesh.
  const double R = 3 * volume / area;
  const auto inner_volume = [&](double t) { return t >= R ? 0.0 : volume * std::pow(1 - t / R, 3); };
  const auto size_at = [&](double t) {
    if (t <= opt.fine_depth) return opt.h;
    if (t >= opt.fine_depth + opt.grade_width) return opt.h_core;
    return opt.h + (opt.h_core - opt.h) * (t - opt.fine_depth) / opt.grade_width;
  };
  constexpr int kLayers = 2000;
  double veff = 0;
  for (int i = 0; i < kLayers; ++i) {
    const double t0 = R * i / kLayers, t1 = R * (i + 1) / kLayers;
    const double r = opt.h / size_at(0.5 * (t0 + t1));
    veff += (inner_volume(t0) - inner_volume(t1)) * r * r * r;
  }
  e.effective_volume = veff;
  e.tets = kTetsPerSizeCubed * veff / (opt.h * opt.h * opt.h);
  e.bytes = kMeshBytesPerTet * e.tets;
  return e;
}

void check_surface_meshing_options(const SurfaceMeshingOptions& o) {
  if (o.algorithm3d != 10 && o.algorithm3d != 1)
    throw UsageError(fmt::format("unknown 3-D algorithm {} (use 10 = HXT or 1 = Delaunay)", o.algorithm3d));
  if (!std::isfinite(o.h)) throw UsageError("surface meshing: element size h must be finite");
  if (o.threads < 0) throw UsageError(fmt::format("surface meshing: threads must be >= 0 (got {})", o.threads));
  if (o.optimize < 0) throw UsageError(fmt::format("surface meshing: optimize must be >= 0 (got {})", o.optimize));
  if (o.h > 0 && !(o.feature_angle_deg > 0 && o.feature_angle_deg <= 180))
    throw UsageError(
        fmt::format("surface meshing: feature_angle_deg must be in (0, 180] (got {})", o.feature_angle_deg));
  if (!std::isfinite(o.h_core)) throw UsageError("surface meshing: core size h_core must be finite");
  if (o.h_core > 0 && o.h_core > o.h) {
    if (!(o.h > 0))
      throw UsageError(fmt::format("surface meshing: a graded mesh (h_core = {}) needs a surface size h > 0 (got {})",
                                   o.h_core, o.h));
    if (!std::isfinite(o.fine_depth) || o.fine_depth < 0)
      throw UsageError(fmt::format("surface meshing: graded mesh: fine_depth must be >= 0 (got {})", o.fine_depth));
    if (!std::isfinite(o.grade_width) || o.grade_width <= 0)
      throw UsageError(fmt::format("surface meshing: graded mesh: grade_width must be > 0 (got {})", o.grade_width));
  }
}

double cortex_edge_size(double H0, double elements, double scale) {
  for (const auto& [name, v] : {std::pair{"H0", H0}, std::pair{"elements", elements}, std::pair{"scale", scale}})
    if (!std::isfinite(v) || v <= 0)
      throw UsageError(fmt::format("cortex edge size: {} must be positive and finite (got {})", name, v));
  return H0 / elements * scale;
}

RunCostPrediction predict_run_cost(double tets, double dt, double t_end, double rate) {
  for (const auto& [name, v] :
       {std::pair{"tets", tets}, std::pair{"dt", dt}, std::pair{"t_end", t_end}, std::pair{"rate", rate}})
    if (!std::isfinite(v) || v <= 0)
      throw UsageError(fmt::format("run cost: {} must be positive and finite (got {})", name, v));
  RunCostPrediction p;
  p.dt = dt;
  const double steps = std::ceil(t_end / dt - 1e-9);
  p.steps = steps < 9e18 ? static_cast<long long>(steps) : std::numeric_limits<long long>::max();
  p.tet_steps = steps * tets;
  p.seconds = p.tet_steps / rate;
  return p;
}

// gmsh's 3-D meshing with its terminal output captured when quiet; on failure the captured
// text is handed to `captured` for the error message.
static void generate_volume_mesh(bool quiet, std::string& captured) {
  OutputCapture capture(quiet);
  try {
    gmsh::model::mesh::generate(3);
  } catch (...) {
    captured = capture.release();
    throw;
  }
}

TetMesh generate_ellipsoid(const EllipsoidSpec& spec) {
  check_ellipsoid_spec(spec);
  const bool graded = spec.h_core > spec.h;
  std::string source = fmt::format("gmsh ellipsoid a={} b={} c={} h={}", spec.a, spec.b, spec.c, spec.h);
  if (graded)
    source += fmt::format(" h_core={} fine_depth={} grade_width={}", spec.h_core, spec.fine_depth, spec.grade_width);
  source += fmt::format(" algorithm3d={}", spec.algorithm3d);

  TetMesh mesh;
  size_t surface_triangles = 0;
  {
    GmshSession session(spec.verbose, spec.threads);
    std::string captured;
    try {
      gmsh::model::add("ellipsoid");
      const int vol = gmsh::model::occ::addSphere(0, 0, 0, 1.0);
      gmsh::model::occ::dilate({{3, vol}}, 0, 0, 0, spec.a, spec.b, spec.c);
      gmsh::model::occ::synchronize();
      set_mesh_options(spec.algorithm3d, spec.optimize, spec.seed);
      if (graded) {
        gmsh::vectorpair boundary;
        gmsh::model::getBoundary({{3, vol}}, boundary, /*combined=*/false, /*oriented=*/false,
                                 /*recursive=*/false);
        std::vector<double> surfaces;
        for (const auto& dt : boundary) surfaces.push_back(dt.second);
        // The Distance field samples each surface with spacing (bounding-box diagonal) /
        // NumPointsPerCurve; choose spacing ~h so the distance is accurate to well below h
        // beyond the fine layer (the size there is h whatever the error).
        const double diag = 2.0 * std::sqrt(spec.a * spec.a + spec.b * spec.b + spec.c * spec.c);
        const double samples = std::clamp(std::ceil(diag / spec.h), 20.0, 4000.0);
        const int dist = gmsh::model::mesh::field::add("Distance");
        gmsh::model::mesh::field::setNumbers(dist, "SurfacesList", surfaces);
        gmsh::model::mesh::field::setNumber(dist, "NumPointsPerCurve", samples);
        const int thr = gmsh::model::mesh::field::add("Threshold");
        gmsh::model::mesh::field::setNumber(thr, "InField", dist);
        gmsh::model::mesh::field::setNumber(thr, "SizeMin", spec.h);
        gmsh::model::mesh::field::setNumber(thr, "SizeMax", spec.h_core);
        gmsh::model::mesh::field::setNumber(thr, "DistMin", spec.fine_depth);
        gmsh::model::mesh::field::setNumber(thr, "DistMax", spec.fine_depth + spec.grade_width);
        gmsh::model::mesh::field::setAsBackgroundMesh(thr);
        gmsh::option::setNumber("Mesh.MeshSizeMin", spec.h);
        gmsh::option::setNumber("Mesh.MeshSizeMax", spec.h_core);
      } else {
        gmsh::option::setNumber("Mesh.MeshSizeMin", spec.h);
        gmsh::option::setNumber("Mesh.MeshSizeMax", spec.h);
      }
      generate_volume_mesh(!spec.verbose, captured);
      mesh = take_tets_from_gmsh(source, surface_triangles);
    } catch (const std::string& e) {
      std::string msg = source + ": gmsh failed: " + e;
      const std::string more = logged_errors();
      if (!more.empty() && more.find(e) == std::string::npos) msg += " (" + more + ")";
      const std::string plc = line_with(captured, "PLC Error");
      if (!plc.empty()) msg += " [" + plc + "]";
      throw NumericalError(msg + "; try another --size or --algorithm");
    }
  }  // gmsh finalised here: its memory is released before validation
  validate_generated(mesh, surface_triangles);
  return mesh;
}

TetMesh mesh_surface_interior(const SurfaceMesh& surface, double h, int algorithm3d) {
  SurfaceMeshingOptions opt;
  opt.h = h;
  opt.algorithm3d = algorithm3d;
  return mesh_surface_interior(surface, opt);
}

TetMesh mesh_surface_interior(const SurfaceMesh& s, const SurfaceMeshingOptions& opt) {
  const std::string src = s.source.empty() ? std::string("<surface>") : s.source;
  const index_t nv = s.num_vertices(), nf = s.num_faces();
  if (nv < 4 || nf < 4)
    throw_data_error("empty", src, 0,
                     fmt::format("a closed surface needs at least 4 vertices and 4 triangles (got {} and {})", nv, nf));
  for (index_t v = 0; v < nv; ++v)
    if (!s.V.row(v).allFinite())
      throw_data_error("nan-coordinate", src, 0, fmt::format("vertex {} has a non-finite coordinate", v + 1));
  for (index_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      if (s.F(f, k) < 0 || s.F(f, k) >= nv)
        throw_data_error("index-range", src, 0,
                         fmt::format("triangle {} refers to vertex {} (valid: 1..{})", f + 1, s.F(f, k) + 1, nv));
  if (const std::string bad = check_closed_oriented_manifold(s); !bad.empty())
    throw_data_error("not-closed", src, 0,
                     bad + "; meshing the interior needs a closed, consistently oriented surface");
  // Two failures gmsh would report as a self-intersection: several closed pieces (one volume
  // needs one boundary) and an inward orientation (a consistently oriented surface whose
  // enclosed volume is negative).
  if (const index_t comps = count_components(s); comps > 1)
    throw_data_error("components", src, 0,
                     fmt::format("the surface has {} separate connected components; meshing the interior needs one "
                                 "closed surface: split it into one file per component and mesh each",
                                 comps));
  if (const real_t vol = enclosed_volume(s); !(vol > 0))
    throw_data_error("inward-oriented", src, 0,
                     fmt::format("the surface is oriented inward (enclosed volume {:g} <= 0: its triangles are "
                                 "clockwise seen from outside); reverse the orientation (swap two indices of every "
                                 "triangle) and retry",
                                 vol));
  check_surface_meshing_options(opt);
  const bool graded = opt.h > 0 && opt.h_core > opt.h;

  std::string source = src + fmt::format(" (interior meshed by gmsh, h={}", opt.h);
  if (graded)
    source += fmt::format(" h_core={} fine_depth={} grade_width={}", opt.h_core, opt.fine_depth, opt.grade_width);
  source += fmt::format(", algorithm3d={})", opt.algorithm3d);
  TetMesh mesh;
  size_t surface_triangles = 0;
  {
    GmshSession session(opt.verbose, opt.threads);
    std::string captured;
    try {
      gmsh::model::add("surface");
      const int surf = gmsh::model::addDiscreteEntity(2);
      std::vector<std::size_t> tags(static_cast<size_t>(nv));
      std::vector<double> xyz(static_cast<size_t>(nv) * 3);
      for (index_t v = 0; v < nv; ++v) {
        tags[static_cast<size_t>(v)] = static_cast<std::size_t>(v) + 1;
        for (int k = 0; k < 3; ++k) xyz[3 * static_cast<size_t>(v) + k] = s.V(v, k);
      }
      gmsh::model::mesh::addNodes(2, surf, tags, xyz);
      std::vector<std::size_t> tri(static_cast<size_t>(nf) * 3);
      for (index_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) tri[3 * static_cast<size_t>(f) + k] = static_cast<std::size_t>(s.F(f, k)) + 1;
      gmsh::model::mesh::addElementsByType(surf, kGmshTri3, {}, tri);

      set_mesh_options(opt.algorithm3d, opt.optimize, 0);
      if (opt.h > 0) {
        // Split into patches that each admit a single parametrisation, then remesh them.
        gmsh::model::mesh::classifySurfaces(opt.feature_angle_deg * std::numbers::pi / 180.0, /*boundary=*/true,
                                            /*forReparametrization=*/true, /*curveAngle=*/std::numbers::pi);
        gmsh::model::mesh::createGeometry();
        if (graded) {
          gmsh::vectorpair faces;
          gmsh::model::getEntities(faces, 2);
          std::vector<double> face_tags;
          for (const auto& dt : faces) face_tags.push_back(dt.second);
          // As in generate_ellipsoid: sampling spacing ~h along the bounding-box diagonal.
          double lo[3], hi[3];
          for (int k = 0; k < 3; ++k) {
            lo[k] = s.V.col(k).minCoeff();
            hi[k] = s.V.col(k).maxCoeff();
          }
          const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                        (hi[2] - lo[2]) * (hi[2] - lo[2]));
          const double samples = std::clamp(std::ceil(diag / opt.h), 20.0, 4000.0);
          const int dist = gmsh::model::mesh::field::add("Distance");
          gmsh::model::mesh::field::setNumbers(dist, "SurfacesList", face_tags);
          gmsh::model::mesh::field::setNumber(dist, "NumPointsPerCurve", samples);
          const int thr = gmsh::model::mesh::field::add("Threshold");
          gmsh::model::mesh::field::setNumber(thr, "InField", dist);
          gmsh::model::mesh::field::setNumber(thr, "SizeMin", opt.h);
          gmsh::model::mesh::field::setNumber(thr, "SizeMax", opt.h_core);
          gmsh::model::mesh::field::setNumber(thr, "DistMin", opt.fine_depth);
          gmsh::model::mesh::field::setNumber(thr, "DistMax", opt.fine_depth + opt.grade_width);
          gmsh::model::mesh::field::setAsBackgroundMesh(thr);
          gmsh::option::setNumber("Mesh.MeshSizeMin", opt.h);
          gmsh::option::setNumber("Mesh.MeshSizeMax", opt.h_core);
        } else {
          gmsh::option::setNumber("Mesh.MeshSizeMin", opt.h);
          gmsh::option::setNumber("Mesh.MeshSizeMax", opt.h);
        }
      } else {
        // One patch, no reparametrisation: the triangles stay as given. Interior sizes are
        // interpolated from the boundary edge lengths.
        gmsh::model::mesh::classifySurfaces(std::numbers::pi, /*boundary=*/true, /*forReparametrization=*/false,
                                            std::numbers::pi);
        gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 1);
      }
      gmsh::vectorpair patches;
      gmsh::model::getEntities(patches, 2);
      std::vector<int> patch_tags;
      for (const auto& dt : patches) patch_tags.push_back(dt.second);
      const int loop = gmsh::model::geo::addSurfaceLoop(patch_tags);
      gmsh::model::geo::addVolume({loop});
      gmsh::model::geo::synchronize();
      generate_volume_mesh(!opt.verbose, captured);
      mesh = take_tets_from_gmsh(source, surface_triangles);
    } catch (const std::string& e) {
      std::string msg = "gmsh could not mesh the interior: " + e;
      const std::string more = logged_errors();
      if (!more.empty() && more.find(e) == std::string::npos) msg += " (" + more + ")";
      const std::string plc = line_with(captured, "PLC Error");
      if (!plc.empty() || e.find("PLC Error") != std::string::npos || e.find("intersect") != std::string::npos) {
        if (!plc.empty()) msg += " [" + plc + "]";
        throw_data_error("self-intersection", src, 0,
                         msg +
                             "; the surface intersects itself: repair it (e.g. remove the self-intersections "
                             "in MeshLab or PyMeshFix) before meshing");
      }
      throw_data_error("mesh-failed", src, 0, msg + "; check that the surface is closed and does not self-intersect");
    }
  }
  validate_generated(mesh, surface_triangles);
  return mesh;
}

}  // namespace cf
