#pragma once
// Analytic test and template surfaces: icospheres, ellipsoids, and radially perturbed
// ("brain-like") icospheres for the benchmark. All are closed, one component, chi = 2, with
// faces counter-clockwise seen from outside (outward normal (V1-V0) x (V2-V0)).
#include <vector>

#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

/// The icosahedron subdivided `levels` times (each triangle into 4, new vertices pushed onto
/// the sphere), centred at 0 with radius `radius`.
///   #V = 10 * 4^levels + 2 (levels 5: 10 242, 6: 40 962, 7: 163 842, 8: 655 362)
///   #F = 20 * 4^levels
/// Deterministic (same vertex order on every run). Throws UsageError when levels is not in 0..9.
SurfaceMesh make_icosphere(int levels, real_t radius = 1.0);

/// Ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1: the unit icosphere's vertices scaled per axis.
SurfaceMesh make_ellipsoid(int levels, real_t a, real_t b, real_t c);

/// Exact mean curvature H = (k1 + k2)/2 of that ellipsoid (positive: convex, outward normal)
/// at points P (#P x 3) lying on it: H = div(n)/2 with n = grad f/|grad f|,
/// f = x^2/a^2 + y^2/b^2 + z^2/c^2. Returns #P values (1/length).
std::vector<real_t> ellipsoid_mean_curvature(const MatX3r& P, real_t a, real_t b, real_t c);

/// A star-shaped, gently folded surface for benchmarks: unit icosphere direction d scaled to
///   r(d) = 1 + 0.12 d_x d_y + 0.08 (d_z^2 - 1/3) + amp * sin(freq d_x) sin(freq d_y) sin(freq d_z)
/// then multiplied per axis by (1.0, 0.85, 0.7) (an elongated brain-like blob). Radial
/// modulation of a sphere with r > 0 never self-intersects, so the result is embedded.
SurfaceMesh make_brainlike_surface(int levels, real_t amp = 0.04, real_t freq = 9.0);

}  // namespace cf::analysis
