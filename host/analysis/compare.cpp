#include "host/analysis/compare.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>

#include "host/analysis/smoothing.hpp"
#include "host/analysis/sparse_cholesky.hpp"
#include "host/analysis/textures.hpp"
#include "host/analysis/topology.hpp"
#include "host/core/error.hpp"

namespace cf::analysis {

namespace {
class Stopwatch {
 public:
  Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
  double lap() {
    const auto t = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(t - t0_).count();
    t0_ = t;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point t0_;
};
}  // namespace

FoldWavelength surface_wavelength(const SurfaceAnalysis& r, const MatX3i& F, const WavelengthOptions& opt) {
  FoldWavelength w = fold_wavelength(r.sphere, F, r.a2, r.check.area, opt);
  if (!r.gate_passed && w.status == "OK") w.status = "GATE";
  return w;
}

SurfaceAnalysis analyze_surface(const SurfaceMesh& s, const CompareOptions& opt, real_t smooth_time) {
  SurfaceAnalysis r;
  Stopwatch sw;
  r.check = require_valid_surface(s, opt.check);
  if (s.num_vertices() < opt.eigen.num_pairs + 2)
    throw DataError("too-small", (s.source.empty() ? std::string("surface") : s.source) + ": " +
                                     std::to_string(s.num_vertices()) + " vertices are too few for " +
                                     std::to_string(opt.eigen.num_pairs) +
                                     " eigenpairs (use a finer surface or fewer eigenpairs)");
  r.times.check = sw.lap();

  SurfaceOperators op = assemble_operators(s, opt.operators);
  r.clamped_faces = op.clamped_faces;
  r.vertex_area = op.ML;
  if (opt.mass == MassKind::Lumped) op.M = diagonal_matrix(op.ML);  // M below is the mass in use
  const SparseMatrix& Mused = op.M;
  const VertexAdjacency adj = vertex_adjacency(s.num_vertices(), s.F);
  r.times.operators = sw.lap();

  const MatX3r N = vertex_normals_area_weighted(s);
  r.a1 = normal_edge_angle(s, adj, N);
  r.a1_curvature = normal_edge_angle_curvature(s, adj, r.a1);
  r.a2 = mean_curvature_cotangent(s, op, N);
  r.times.textures = sw.lap();

  // Fold descriptors (host/analysis/descriptors.hpp): k1/k2, SI and CV from the surface, SD
  // from its convex hull. Computed here only when the compared texture is one of them (it is
  // smoothed next); otherwise in the smoothing chain below, beside the eigen chain, with the
  // one hull that the global shape uses.
  const bool texture_is_curvature = opt.texture == TextureKind::ShapeIndex || opt.texture == TextureKind::Curvedness;
  const bool texture_is_depth = opt.texture == TextureKind::SulcalDepth;
  std::optional<ConvexHull> hull;
  auto curvature_descriptors = [&]() {
    r.curvatures = principal_curvatures(s, N);
    r.shape_index = shape_index(r.curvatures);
    r.curvedness = curvedness(r.curvatures);
  };
  auto depth_descriptor = [&]() {
    if (!hull) hull = convex_hull(s.V);
    r.sulcal_depth = sulcal_depth(s, *hull);
  };
  if (texture_is_curvature) curvature_descriptors();
  if (texture_is_depth) depth_descriptor();
  r.times.descriptors = sw.lap();

  const Eigen::VectorXd& raw = [&]() -> const Eigen::VectorXd& {
    switch (opt.texture) {
      case TextureKind::A1:
        return r.a1;
      case TextureKind::A1Curvature:
        return r.a1_curvature;
      case TextureKind::A2:
        return r.a2;
      case TextureKind::SulcalDepth:
        return r.sulcal_depth;
      case TextureKind::ShapeIndex:
        return r.shape_index;
      case TextureKind::Curvedness:
        return r.curvedness;
    }
    return r.a2;
  }();
  SmoothingOptions so;
  so.total_time = smooth_time;
  so.steps = opt.smooth_steps;
  so.force_simplicial = opt.eigen.force_simplicial;
  // The smoothing chain (factor M + dtau K, N solves; then the convex hull, the global shape and
  // the fold descriptors of the surface) and the eigen chain (factor K - sigma M, ARPACK) are
  // independent: with >= 2 threads they run side by side, one thread each (measured on a
  // 164k-vertex surface: whole analysis 3.6-4.0 s instead of 5.0-5.9 s one after the other,
  // bench/bench_analysis --levels 7 [--no-overlap], before the descriptors existed; with them
  // the two chains take 2.2 and 2.7 s at 1 thread, docs/solver.md "Analysis speed"). The
  // sequential path is a plain call, not an `if (false)` parallel region: inside one, CHOLMOD +
  // OpenBLAS ran 5x slower here.
  // Each chain is sequential inside (BLAS pinned to one thread, nested OpenMP regions inactive),
  // so the bits do not depend on the thread count (the symbolic analysis does not change the
  // factor's values); the cost is a second symbolic analysis and two factors alive at once.
  double t_smooth = 0, t_shape = 0, t_eigen = 0, t_descriptors = 0;
  auto smoothing_chain = [&](SparseCholesky& chol, bool release) {
    Stopwatch w;
    r.texture = heat_smooth(op.K, Mused, raw, so, &chol);
    if (release) chol.clear();
    t_smooth = w.lap();
    if (opt.global_shape) {
      if (!hull) hull = convex_hull(s.V);
      r.shape = global_shape(s, *hull);
    }
    t_shape = w.lap();
    if (opt.descriptors && !texture_is_curvature) curvature_descriptors();
    if (opt.descriptors && opt.global_shape && !texture_is_depth) depth_descriptor();
    hull.reset();
    t_descriptors = w.lap();
  };
  auto eigen_chain = [&](SparseCholesky& chol) {
    Stopwatch w;
    r.eig = laplace_beltrami_eigenpairs(op.K, Mused, s.V, opt.eigen, &chol);
    t_eigen = w.lap();
  };
  const bool side_by_side = opt.overlap_chains && s.num_vertices() <= opt.overlap_max_vertices &&
                            omp_get_max_threads() > 1 && !omp_in_parallel();
  if (side_by_side) {
    std::exception_ptr err_smooth, err_eigen;
#pragma omp parallel sections num_threads(2)
    {
#pragma omp section
      {
        try {
          SparseCholesky chol;
          smoothing_chain(chol, true);
        } catch (...) {
          err_smooth = std::current_exception();
        }
      }
#pragma omp section
      {
        try {
          SparseCholesky chol;
          eigen_chain(chol);
        } catch (...) {
          err_eigen = std::current_exception();
        }
      }
    }
    if (err_smooth) std::rethrow_exception(err_smooth);
    if (err_eigen) std::rethrow_exception(err_eigen);
  } else {
    // One after the other, the two matrices share one symbolic analysis (same pattern; METIS,
    // which CHOLMOD picks on large surfaces, costs as much as a numeric factorisation).
    SparseCholesky chol;
    smoothing_chain(chol, false);
    eigen_chain(chol);
  }
  r.times.smoothing = t_smooth;
  r.times.shape = t_shape;
  r.times.descriptors += t_descriptors;
  r.times.eigen = t_eigen;
  r.times.overlapped = side_by_side;
  sw.lap();

  r.selection = select_eigenfunctions(r.eig, Mused, s.V, adj, opt.selection);
  r.times.selection = sw.lap();

  if (r.selection.ok()) {
    r.sphere = spherical_map(r.selection);
    r.quality = map_quality(r.sphere, s.F, op.face_area);
    r.gate_passed = map_passes_gate(r.quality, opt.gate);
  }
  r.times.map = sw.lap();
  // The wavelength needs a spherical map (status NO-MAP without one); on a map that failed the
  // gate (some flipped triangles) it is computed and flagged GATE instead of OK.
  if (opt.descriptors) r.wavelength = surface_wavelength(r, s.F, opt.wavelength);
  r.times.descriptors += sw.lap();

  if (!r.eig.checks_passed)
    r.status = "EIGEN";
  else if (!r.selection.ok())
    r.status = "NODAL";
  else if (!r.gate_passed)
    r.status = "GATE";
  else
    r.status = "OK";

  return r;
}

CompareResult compare_surfaces(const SurfaceMesh& A, const SurfaceMesh& B, const CompareOptions& opt) {
  CompareResult res;
  // Both inputs are checked before any heavy work, so a bad B is reported at once.
  const SurfaceCheck ca = require_valid_surface(A, opt.check);
  require_valid_surface(B, opt.check);
  res.smooth_time = opt.smooth_time >= 0 ? opt.smooth_time : default_smoothing_time(ca.area);
  res.a = analyze_surface(A, opt, res.smooth_time);
  res.b = analyze_surface(B, opt, res.smooth_time);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (res.a.status != "OK") {
    res.status = res.a.status + "(A)";
  } else if (res.b.status != "OK") {
    res.status = res.b.status + "(B)";
  }
  if (!res.status.empty()) {
    for (Correlation* c : {&res.r_ab, &res.r_ab_weighted, &res.r_ba, &res.r_ba_weighted}) {
      c->r = nan;
      c->ok = false;
      c->status = res.status;
    }
    return res;
  }
  Stopwatch sw;
  res.a_on_b = resample_on_sphere(res.a.sphere, A.F, res.a.texture, res.b.sphere, &res.stats_ab, opt.resample);
  res.b_on_a = resample_on_sphere(res.b.sphere, B.F, res.b.texture, res.a.sphere, &res.stats_ba, opt.resample);
  res.r_ab = pearson(res.a_on_b, res.b.texture);
  res.r_ab_weighted = pearson_weighted(res.a_on_b, res.b.texture, res.b.vertex_area);
  res.r_ba = pearson(res.b_on_a, res.a.texture);
  res.r_ba_weighted = pearson_weighted(res.b_on_a, res.a.texture, res.a.vertex_area);
  res.resample_seconds = sw.lap();
  res.status = res.r_ab.ok && res.r_ba.ok ? "OK" : res.r_ab.status;
  return res;
}

}  // namespace cf::analysis
