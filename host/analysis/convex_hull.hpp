#pragma once
// 3-D convex hull (Quickhull, Barber, Dobkin & Huhdanpaa 1996) and the global shape measures
// that need it. Hand-rolled because none of the project's dependencies (Eigen, CGAL-free
// Debian set: nanoflann, gmsh's C++ API, SuiteSparse) exposes a hull of a point set; qhull is
// not in the dependency list. Robustness: a point counts as outside a face only when its
// distance exceeds eps = 1e-11 x (bounding-box diagonal), so coplanar and duplicate points
// (cube faces, grids) are absorbed instead of creating slivers; the result's faces are
// oriented outward (counter-clockwise seen from outside).
#include <Eigen/Core>

#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

struct ConvexHull {
  MatX3i F;           ///< #H x 3 triangles indexing the input points, outward
  real_t area = 0;    ///< total hull area
  real_t volume = 0;  ///< enclosed volume
};

/// P: #P x 3 points. Throws DataError "degenerate-points" when they are coplanar (no 3-D hull)
/// or fewer than 4, NumericalError if the hull's horizon becomes inconsistent.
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

}  // namespace cf::analysis
