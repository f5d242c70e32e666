#pragma once
// The whole comparison of two closed surfaces (seed paper section II.C; docs/analysis-pipeline.md):
//   per surface: input checks -> operators (K, M, ML, Amix) -> textures A1, A2 -> heat
//   smoothing of the chosen texture -> 10 Laplace-Beltrami eigenpairs -> nodal domains and
//   selection of three eigenfunctions -> spherical map and its quality gate -> area, volume,
//   gyrification index;
//   across: A's texture resampled onto B's sphere-map vertices and B's onto A's, Pearson
//   correlations (plain and area-weighted) in both directions.
// Statuses are strings the user sees: "OK", "NODAL" (fewer than 3 eigenfunctions with 2 nodal
// domains), "EIGEN" (an eigen post-check failed), "GATE" (spherical map not bijective within
// the gate), "CONSTANT" (a texture has zero variance). A problem on one surface makes the
// correlations NaN, never silently computed from a bad map.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "host/analysis/convex_hull.hpp"
#include "host/analysis/correlation.hpp"
#include "host/analysis/descriptors.hpp"
#include "host/analysis/eigensolver.hpp"
#include "host/analysis/input_check.hpp"
#include "host/analysis/operators.hpp"
#include "host/analysis/resample.hpp"
#include "host/analysis/selection.hpp"
#include "host/analysis/spherical_map.hpp"
#include "host/analysis/textures.hpp"
#include "host/mesh/surface_mesh.hpp"

namespace cf::analysis {

// TextureKind: host/analysis/textures.hpp; MassKind: host/analysis/operators.hpp.
struct CompareOptions {
  TextureKind texture = kDefaultTexture;
  /// Total heat-smoothing time T in length^2 of the inputs; < 0: default_smoothing_time(area
  /// of surface A), used for both surfaces; 0: no smoothing.
  real_t smooth_time = -1;
  int smooth_steps = 10;
  MassKind mass = MassKind::Consistent;  ///< M used by smoothing and the eigenproblem
  EigenOptions eigen;                    ///< eigen.num_pairs = number of eigenpairs (10)
  SelectionOptions selection;
  MapGate gate;
  ResampleOptions resample;
  OperatorOptions operators;
  SurfaceCheckOptions check;
  bool global_shape = true;  ///< compute the convex hull and gyrification index (and SD)
  /// Compute every fold descriptor (k1/k2, SI, CV, SD, the fold wavelength) for the analysis
  /// record; false computes only the compared texture (a study stores no descriptor, so its
  /// comparisons skip them; the wavelength's status stays "").
  bool descriptors = true;
  WavelengthOptions wavelength;  ///< degree range of the fold wavelength (host/analysis/descriptors.hpp)
  /// Run the smoothing chain (+ convex hull) and the eigen chain side by side when >= 2 OpenMP
  /// threads are available and the surface has at most `overlap_max_vertices` vertices (same
  /// bits either way). Side by side, two Cholesky factors are alive at once: measured peak RSS
  /// 470 vs 290 MB at 164k vertices, 1.58 vs 0.98 GB at 655k (bench/bench_analysis), so large
  /// surfaces run the chains one after the other to bound memory.
  bool overlap_chains = true;
  index_t overlap_max_vertices = 300000;
};

/// Wall-clock seconds per phase (informational; never asserted). With `overlapped`, smoothing
/// + shape + the descriptors of the surface (k1/k2, SI, CV, SD; not the wavelength, which needs
/// the map) ran at the same time as eigen (wall time of the pair = the larger of the two).
struct PhaseTimes {
  double check = 0, operators = 0, textures = 0, descriptors = 0, smoothing = 0, eigen = 0, selection = 0, map = 0,
         shape = 0;
  bool overlapped = false;
};

struct SurfaceAnalysis {
  SurfaceCheck check;
  GlobalShape shape;
  index_t clamped_faces = 0;
  Eigen::VectorXd a1;              ///< #V radians (raw)
  Eigen::VectorXd a1_curvature;    ///< #V 1/length (raw)
  Eigen::VectorXd a2;              ///< #V 1/length (raw)
  PrincipalCurvatures curvatures;  ///< #V k1 >= k2, 1/length (Rusinkiewicz 2004)
  Eigen::VectorXd shape_index;     ///< #V SI, dimensionless
  Eigen::VectorXd curvedness;      ///< #V CV, 1/length
  Eigen::VectorXd sulcal_depth;    ///< #V SD, length (empty when global_shape is off and SD not chosen)
  FoldWavelength wavelength;       ///< of A2 on the sphere map (NO-MAP without one, GATE when it failed the gate)
  Eigen::VectorXd texture;         ///< #V chosen texture after smoothing
  Eigen::VectorXd vertex_area;     ///< #V lumped areas (weights of the area-weighted Pearson)
  EigenResult eig;
  Selection selection;
  MatX3r sphere;  ///< #V x 3 (empty unless selection OK)
  MapQuality quality;
  bool gate_passed = false;
  std::string status;  ///< "OK", "EIGEN", "NODAL", "GATE"
  PhaseTimes times;
};

/// The fold wavelength of an analysed surface `s` (r = analyze_surface(s, ...)): of its raw A2
/// on its sphere map; status NO-MAP without a map, GATE (still computed) when the map failed
/// the gate. The one definition analyze_surface (descriptors on) and a study's
/// `[analysis] wavelength` use.
FoldWavelength surface_wavelength(const SurfaceAnalysis& r, const MatX3i& F, const WavelengthOptions& opt);

/// Analyses one surface; `smooth_time` is T in length^2 (already resolved, >= 0). Throws
/// DataError when the input checks fail (or "too-small": fewer vertices than eigenpairs + 2).
SurfaceAnalysis analyze_surface(const SurfaceMesh& s, const CompareOptions& opt, real_t smooth_time);

struct CompareResult {
  SurfaceAnalysis a, b;
  real_t smooth_time = 0;  ///< T actually used (length^2)
  Eigen::VectorXd a_on_b;  ///< #V_B: A's texture resampled at B's sphere-map vertices
  Eigen::VectorXd b_on_a;  ///< #V_A
  ResampleStats stats_ab, stats_ba;
  Correlation r_ab, r_ab_weighted;  ///< corr(a_on_b, B's texture), weights = B's vertex areas
  Correlation r_ba, r_ba_weighted;  ///< corr(b_on_a, A's texture), weights = A's vertex areas
  std::string status;               ///< "OK" or the first problem, e.g. "NODAL(A)"
  double resample_seconds = 0;
};

CompareResult compare_surfaces(const SurfaceMesh& A, const SurfaceMesh& B, const CompareOptions& opt = {});

}  // namespace cf::analysis
