#pragma once
// 3-D convex hull (Qhull, libqhull_r: Barber, Dobkin & Huhdanpaa 1996, option "Qt") and the
// global shape measures that need it. Robustness: Qhull merges facets that are coplanar within
// its own estimate of the rounding error, so coplanar, nearly coplanar and duplicate points (cube
// faces, grids, 10^5-10^6 points of a finely meshed real surface) are absorbed instead of
// creating slivers or an inconsistent horizon. The result's faces are triangles indexing the
// input points, oriented outward (counter-clockwise seen from outside), in a canonical order
// (each rotated to start at its smallest index, then sorted) that does not depend on Qhull's
// internals; points that are not hull vertices are not referenced.
#include <Eigen/Core>

#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

struct ConvexHull {
  MatX3i F;           ///< #H x 3 triangles indexing the input points, outward
  real_t area = 0;    ///< total hull area
  real_t volume = 0;  ///< enclosed volume
};

/// P: #P x 3 points. Throws DataError "degenerate-points" when they are fewer than 4, not
/// finite, all equal, coplanar or collinear (no 3-D hull), or when the hull's area or volume is
/// not representable as a positive double (magnitudes near 1e150 and beyond, or 1e-150 and
/// below); NumericalError with Qhull's message for any other Qhull failure.
ConvexHull convex_hull(const MatX3r& P);

/// Area, enclosed volume and gyrification index (surface area / convex-hull area; 1 for a
/// convex surface, > 1 when folded) of a closed outward surface.
struct GlobalShape {
  real_t area = 0;
  real_t volume = 0;  ///< divergence theorem, sum_f V0.(V1 x V2)/6
  real_t hull_area = 0;
  real_t hull_volume = 0;
  real_t gyrification_index = 0;
};

GlobalShape global_shape(const SurfaceMesh& s);
/// The same with the hull of s.V already computed (convex_hull(s.V)).
GlobalShape global_shape(const SurfaceMesh& s, const ConvexHull& hull);

}  // namespace cf::analysis
