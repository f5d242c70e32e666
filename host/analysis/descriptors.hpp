#pragma once
// Fold descriptors of a closed surface (docs/analysis-pipeline.md, "Fold descriptors"):
// per-vertex textures SD (sulcal depth), SI (shape index), CV (curvedness) and the per-surface
// fold wavelength. Conventions (the same as host/analysis/textures.hpp):
//   * faces counter-clockwise seen from outside; vertex normals area-weighted, outward;
//   * curvature is positive where the surface bends away from its outward normal (convex,
//     gyral crowns): a sphere of radius r has k1 = k2 = +1/r, like A2's H = +1/r.
//
// Principal curvatures k1 >= k2 [1/length]: Rusinkiewicz, "Estimating curvatures and their
//   derivatives on triangle meshes", 3DPVT 2004. Per face, the second fundamental form II (2x2,
//   in an orthonormal frame of the face plane) is the least-squares solution of
//   II (e . u, e . v) = (dn . u, dn . v) over the three edges e with dn the difference of the
//   vertex normals along the edge; per vertex, the face tensors are re-expressed in the vertex's
//   tangent frame (the face frame rotated onto the vertex tangent plane) and averaged with the
//   vertex's Meyer mixed-Voronoi area inside each face as weight; k1, k2 are its eigenvalues.
//   Works on open meshes too (boundary vertices see fewer faces).
// Shape index (Koenderink & van Doorn, "Surface shape and curvature scales", 1992):
//   SI = (2/pi) atan2(k1 + k2, k1 - k2) in [-1, 1], dimensionless: +1 cap (sphere seen from
//   outside), +0.5 ridge (convex cylinder), 0 saddle, -0.5 rut, -1 cup. A planar vertex
//   (k1 = k2 = 0) gets 0.
// Curvedness: CV = sqrt((k1^2 + k2^2) / 2) [1/length], 1/r on a sphere, 1/(r sqrt 2) on a cylinder.
// Sulcal depth SD [length of the input; normalised units for simulation output]: the Euclidean
//   distance from each vertex to the boundary of the convex hull of the surface's vertices,
//   >= 0, 0 on the hull (gyral crowns touching it), largest in the fundi of deep sulci. For a
//   point inside a convex polytope this distance is min over hull facets of the distance to the
//   facet's plane (exact; found with a KD-tree over facet samples, not by scanning every facet).
// Fold wavelength [length]: the spectrum of the mean curvature over real spherical harmonics on
//   the surface's spherical map (host/analysis/spherical_map.hpp; solid angles are taken in
//   absolute value, so a few flipped triangles count with their area):
//     c_lm = sum_i w_i (H_i - Hbar) Y_lm(S_i),  P(l) = sum_m c_lm^2  (degree variance)
//   with w_i the lumped spherical area of vertex i (a third of the solid angles of its faces, so
//   sum w = 4 pi) and Y_lm orthonormal on the unit sphere. The dominant degree l* maximises P(l)
//   over l_min <= l <= l_max, and lambda = 2 pi R / sqrt(l*(l*+1)) with R = sqrt(area / 4 pi) the
//   radius of the sphere with the surface's area (on a sphere of radius R with bumps of degree l
//   this is the local wavelength of Y_lm, e.g. the distance between crests of a zonal Y_l0 at
//   the equator for large l). Degrees below l_min are the global shape (an ellipsoid's H has
//   power at l = 2, 4); l_max is bounded by the mesh: at most sqrt(#V / 4) (about two vertices
//   per half-wavelength on an even mesh).
#include <Eigen/Core>
#include <string>

#include "host/analysis/convex_hull.hpp"
#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

struct PrincipalCurvatures {
  Eigen::VectorXd k1;  ///< #V larger principal curvature, 1/length
  Eigen::VectorXd k2;  ///< #V smaller principal curvature, 1/length
};

/// Rusinkiewicz 2004 (see above). N: #V x 3 unit outward vertex normals
/// (vertex_normals_area_weighted). Vertices in no face get 0.
PrincipalCurvatures principal_curvatures(const SurfaceMesh& s, const MatX3r& N);

/// (2/pi) atan2(k1 + k2, k1 - k2) per vertex (k1 >= k2), dimensionless in [-1, 1].
Eigen::VectorXd shape_index(const PrincipalCurvatures& k);
/// sqrt((k1^2 + k2^2)/2) per vertex, 1/length.
Eigen::VectorXd curvedness(const PrincipalCurvatures& k);

/// Distance from every vertex of s to the boundary of `hull` (the convex hull of s.V, from
/// convex_hull(s.V)); #V values >= 0 in the length unit of s.V, exactly 0 at hull vertices.
Eigen::VectorXd sulcal_depth(const SurfaceMesh& s, const ConvexHull& hull);
/// The same with the hull computed here (DataError "degenerate-points" as convex_hull).
Eigen::VectorXd sulcal_depth(const SurfaceMesh& s);

struct WavelengthOptions {
  int l_min = 3;   ///< lowest degree counted as folds (below: global shape)
  int l_max = 64;  ///< highest degree computed (further limited by sqrt(#V / 4))
};

struct FoldWavelength {
  std::string status;        ///< "OK", or why there is no estimate ("NO-MAP", "FLAT", "COARSE"); compare sets "GATE"
  int l_min = 0, l_max = 0;  ///< degree range searched (l_max as used, after the mesh limit)
  int degree = 0;            ///< l*, the dominant degree (0 without an estimate)
  double radius = 0;         ///< R = sqrt(area / 4 pi), length
  double wavelength = 0;     ///< 2 pi R / sqrt(l*(l*+1)), length (NaN without an estimate)
  /// sqrt(sum_{l_min <= l <= l_max} P(l) / 4 pi), 1/length: the rms of H in the searched band
  /// (how strong the folds are; on a smooth surface the degree found is discretisation noise).
  double band_rms = 0;
  Eigen::VectorXd power;  ///< P(l), l = 0..l_max ((1/length)^2; P(0) = 0: mean removed)
};

/// The fold wavelength of texture H (#V, normally A2) of the surface with faces F and total
/// area `area`, on its spherical map S (#V x 3 unit vectors; 0 rows: no map, status "NO-MAP").
/// Status "COARSE" when the mesh limit leaves no degree >= l_min, "FLAT" when H is constant.
/// UsageError when l_min < 1 or l_max < l_min. Bitwise deterministic for any thread count.
FoldWavelength fold_wavelength(const MatX3r& S, const MatX3i& F, const Eigen::VectorXd& H, double area,
                               const WavelengthOptions& opt = {});

/// Real orthonormal spherical harmonics at unit vector p for l = 0..l_max: out[l*l + l + m],
/// m = -l..l, with Y_l0 = Pbar_l0(cos theta), Y_lm = sqrt2 Pbar_lm cos(m phi) (m > 0),
/// sqrt2 Pbar_l|m| sin(|m| phi) (m < 0), Pbar the orthonormalised associated Legendre functions
/// without the Condon-Shortley phase (theta from +z, phi = atan2(y, x)). out has (l_max+1)^2
/// entries.
void real_spherical_harmonics(const Eigen::Vector3d& p, int l_max, double* out);

}  // namespace cf::analysis
