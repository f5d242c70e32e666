#pragma once
// Preparation of a coarse or noisy closed triangle surface before it is meshed
// (`cortexfold mesh from-surface --subdivide K --smooth-taubin N`), and the measure that shows
// whether a surface is faceted: the bend angle between adjacent triangles.
//
// Written here rather than taken from a library: Debian's CGAL (libcgal-dev, header-only with
// Boost and GMP) has Loop subdivision and PMP smoothing but is not a dependency of this project
// and would add its compile time and a Surface_mesh round trip for ~150 lines of textbook
// algorithms; gmsh (already a dependency) remeshes a discrete surface on its own flat
// triangles (classifySurfaces + createGeometry reparametrise the piecewise-linear surface) and
// its refinement (refineMesh) splits triangles in their plane, so neither removes facets.
#include "host/mesh/surface_mesh.hpp"

namespace cf {

/// `levels` rounds of Loop subdivision (Loop 1987; weights: odd (edge) vertex 3/8 (a + b) +
/// 1/8 (c + d), even vertex (1 - n beta) v + beta sum(neighbours) with
/// beta = (5/8 - (3/8 + cos(2 pi / n) / 4)^2) / n). Each round splits every triangle into four
/// (orientation kept) and moves the old vertices: the limit surface is C^2 except at
/// extraordinary vertices (C^1). Loop is approximating: the surface shrinks towards its convex
/// parts (the enclosed volume drops; report it). Vertex order: the input vertices first, then
/// one per edge. DataError (kind "not-closed") unless the input is a closed oriented
/// 2-manifold; UsageError for levels < 0 or a result with more than 2^31 vertices.
SurfaceMesh loop_subdivide(const SurfaceMesh& s, int levels);

/// Taubin's lambda|mu smoothing (Taubin 1995) with the umbrella operator
/// L(v) = mean(neighbours) - v: `iterations` pairs of v += lambda L(v), then v += mu L(v).
/// Defaults lambda = 0.5, mu = -0.53: pass-band k_PB = 1/lambda + 1/mu = 0.113, so the shape's
/// low frequencies are kept and the shrinkage of plain Laplacian smoothing is (nearly)
/// cancelled. Not exactly volume-preserving; tests/gen bound the change on a noisy sphere.
/// Connectivity unchanged. DataError unless closed oriented 2-manifold; UsageError for
/// iterations < 0 or lambda, mu not with 0 < lambda < -mu.
SurfaceMesh taubin_smooth(const SurfaceMesh& s, int iterations, double lambda = 0.5, double mu = -0.53);

/// Bend angles of a closed surface: for every edge, the angle between the unit normals of its
/// two triangles, degrees (0 = the two lie in one plane; a faceted surface has large ones at
/// its facet edges). Edges with a degenerate triangle are skipped.
struct BendAngleStats {
  double max_deg = 0, mean_deg = 0, p99_deg = 0;  ///< largest, mean, 99th percentile
  index_t edges = 0;                              ///< edges measured
};
/// DataError unless closed oriented 2-manifold.
BendAngleStats bend_angles(const SurfaceMesh& s);

/// Centroid of the solid a closed outward-oriented surface encloses (divergence theorem: the
/// volume-weighted centroids of the tets (origin, triangle)). DataError when the enclosed
/// volume is not positive.
Eigen::Vector3d enclosed_centroid(const SurfaceMesh& s);

/// The normalisation scale (normalize.hpp: largest |x - c| along any axis) that a tet mesh of
/// this surface will get, predicted before it exists: c = enclosed_centroid (the mean node
/// position of a tet mesh tends to the solid's centroid; a graded mesh's leans towards the
/// surface), the extremes from the surface vertices. Measured on the dHCP brain: 57.50 against
/// 56.96 of its graded H/1.5 mesh and 57.30 of the uniform one; the mean of the surface's own
/// 1 431 vertices would give 61.07.
double predicted_normalization_scale(const SurfaceMesh& s);

}  // namespace cf
