#pragma once
// Volume-mesh generation with the gmsh API. gmsh keeps global state: these functions
// initialise and finalise it per call and must not run concurrently in one process.
#include <string>

#include "host/mesh/surface_mesh.hpp"
#include "host/mesh/tet_mesh.hpp"

namespace cf {

/// Options of ellipsoid generation. Lengths in the mesh's own units.
struct EllipsoidSpec {
  double a = 1.0, b = 1.0, c = 1.0;  ///< semi-axes along x, y, z
  double h = 0.05;                   ///< target edge length (at the surface when graded)
  /// Graded mesh: edge length h within `fine_depth` of the surface, growing linearly to
  /// `h_core` at depth fine_depth + grade_width (gmsh Distance + Threshold fields).
  /// h_core <= h means uniform.
  double h_core = 0.0;
  double fine_depth = 0.0;
  double grade_width = 0.0;
  int algorithm3d = 10;  ///< gmsh Mesh.Algorithm3D: 10 = HXT (parallel, ~10x faster), 1 = Delaunay
  int optimize = 1;      ///< gmsh Mesh.Optimize
  int threads = 0;       ///< gmsh General.NumThreads (0 = OMP default)
  unsigned seed = 0;     ///< recorded; gmsh is deterministic for a given input and thread count
  // --- added by the generation engineer
  bool verbose = false;  ///< let gmsh print its log to the terminal (General.Terminal = 1)
};

/// Throws UsageError naming the EllipsoidSpec field when a value is unusable: non-positive or
/// non-finite axes, h <= 0 or h > the smallest semi-axis, graded (h_core > h) with a negative
/// fine_depth or a non-positive grade_width, unknown algorithm3d (HXT 10 and Delaunay 1 are
/// tested), negative threads.
void check_ellipsoid_spec(const EllipsoidSpec& spec);

/// The size of a mesh predicted before gmsh runs, so that a request that would never finish or
/// would exhaust memory is refused up front with the numbers (cortexfold mesh).
///   tets   = kTetsPerSizeCubed x V_eff / h^3, V_eff = integral over the volume of (h / h(x))^3
///            (= V for a uniform mesh). HXT measured 3.84-3.99 tets per h^3 (semi-axes 1, 0.8,
///            0.65; h = 0.05 and 0.025), Delaunay ~4.6; a regular-tet packing 8.5. The lowest
///            measured value (rounded down to 3.5) is used so that no mesh that fits is refused.
///   bytes  = kMeshBytesPerTet x tets: gmsh's peak grew by 290 bytes per tet (HXT, 1 thread:
///            85.7 MiB at 69 486 tets, 214.5 MiB at 535 302), rounded down to 250.
///   surface_triangles = 2.3 x boundary area / h^2 (equilateral triangles of edge h).
struct MeshSizeEstimate {
  double tets = 0;
  double bytes = 0;
  double surface_triangles = 0;
  double effective_volume = 0;  ///< V_eff, in the mesh's units^3
};
inline constexpr double kTetsPerSizeCubed = 3.5;
inline constexpr double kMeshBytesPerTet = 250;

/// Estimate for generate_ellipsoid(spec) (uniform or graded: h(x) from the depth below the
/// surface, approximating the region deeper than t by the ellipsoid of semi-axes a-t, b-t, c-t).
MeshSizeEstimate estimate_ellipsoid_mesh(const EllipsoidSpec& spec);

/// Estimate for mesh_surface_interior at size h > 0 of a closed surface enclosing `volume` with
/// area `area`.
MeshSizeEstimate estimate_surface_mesh(double volume, double area, double h);

/// Estimate for mesh_surface_interior(surface, opt): uniform at opt.h, or graded as opt says
/// (the region deeper than t approximated by V (1 - t/R)^3, R = 3 volume / area).
struct SurfaceMeshingOptions;
MeshSizeEstimate estimate_surface_mesh(double volume, double area, const SurfaceMeshingOptions& opt);

/// Generates an ellipsoid tet mesh (validated, positive tets, no file_triangles).
/// Geometry: OpenCASCADE unit sphere dilated by (a, b, c) about the origin, so the surface nodes
/// lie on x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 (to OCC precision). Nodes that gmsh leaves outside
/// every tet (none seen, but the OCC sphere's pole/seam points may be) are dropped and the rest
/// renumbered in gmsh node-tag order; tets keep gmsh's order. tet_domain = 1,
/// node_input_id / tet_input_id = identity, source = "gmsh ellipsoid a=... h=...".
/// Calls check_ellipsoid_spec first. gmsh failures -> NumericalError with gmsh's message.
///
/// Measured with gmsh 4.8.4 (generation engineer, see tests/gen):
/// - Sizes: the surface triangles have mean edge ~h (0.98 h), but HXT fills the interior with
///   tets of mean edge ~1.4 h (69.6k tets for semi-axes 1, 0.8, 0.65 at h = 0.05; a regular-tet
///   packing would need ~150k). Delaunay (1) gives ~15 % more tets, mean edge ~1.33 h.
/// - Determinism: Delaunay (1) gives bit-identical meshes run after run, in one process or
///   across processes. HXT (10) does NOT, even at one thread: its output depends on heap
///   addresses (identical only with ASLR off, `setarch -R`), and at 2 threads also on thread
///   timing. The seed comment above does not hold for HXT; store the mesh file when a study
///   must be reproducible, or use algorithm3d = 1.
/// - HXT at >= 2 threads sometimes duplicates a node (bit-identical coordinates, two tags); these
///   are merged here, and the boundary is then checked to be exactly gmsh's surface mesh
///   (NumericalError "internal cracks" otherwise).
TetMesh generate_ellipsoid(const EllipsoidSpec& spec);

/// Tet mesh of the volume bounded by a closed triangle surface, target edge length h
/// (h <= 0: keep the surface triangles as they are and let gmsh size the interior).
TetMesh mesh_surface_interior(const SurfaceMesh& surface, double h, int algorithm3d = 10);

/// Options of mesh_surface_interior (added by the generation engineer).
struct SurfaceMeshingOptions {
  /// Target edge length. h <= 0: the input triangles become the boundary of the tet mesh
  /// unchanged (every surface vertex is a node) and gmsh grades the interior from the boundary
  /// edge lengths. h > 0: the surface is remeshed at size h (gmsh classifySurfaces with
  /// `feature_angle_deg`, createGeometry = one reparametrisable discrete patch per piece) and
  /// the interior is meshed at size h; the new surface approximates the input's piecewise-linear
  /// shape (its nodes lie on the input triangles).
  double h = 0.0;
  double feature_angle_deg = 40.0;  ///< classifySurfaces angle (only for h > 0)
  int algorithm3d = 10;             ///< 10 = HXT, 1 = Delaunay
  int optimize = 1;                 ///< gmsh Mesh.Optimize
  int threads = 0;                  ///< gmsh General.NumThreads (0 = OMP default)
  bool verbose = false;             ///< gmsh log to the terminal
  /// Graded mesh (only with h > 0), as EllipsoidSpec: edge length h within `fine_depth` of the
  /// surface, growing linearly to `h_core` at depth fine_depth + grade_width (gmsh Distance
  /// field to the remeshed surface patches + Threshold field). h_core <= h means uniform.
  double h_core = 0.0;
  double fine_depth = 0.0;
  double grade_width = 0.0;
};

/// Throws UsageError naming the SurfaceMeshingOptions field when a value is unusable: h not
/// finite, unknown algorithm3d, negative threads or optimize, a feature angle outside (0, 180],
/// or graded (h_core > h) with h <= 0, a negative fine_depth or a non-positive grade_width.
void check_surface_meshing_options(const SurfaceMeshingOptions& opt);

/// Surface edge length that puts `elements` elements across the cortical thickness H(0) of the
/// model: H0 / elements in normalised units (H0 from growth.H0, normalised units), times
/// `scale`, the input units per normalised unit (normalize_mesh: the largest |x - c| of the
/// mesh along any axis). UsageError unless all three are finite and > 0.
double cortex_edge_size(double H0, double elements, double scale);

/// Predicted cost of simulating a mesh of `tets` tetrahedra to model time `t_end` at time step
/// `dt`: steps = ceil(t_end / dt - 1e-9) (as steps_to_time), tet_steps = steps x tets,
/// seconds = tet_steps / rate (rate in tet-steps per wall-clock second).
struct RunCostPrediction {
  double dt = 0;
  long long steps = 0;
  double tet_steps = 0;
  double seconds = 0;
};
RunCostPrediction predict_run_cost(double tets, double dt, double t_end, double rate);

/// Default rate for predict_run_cost, tet-steps per wall-clock second: the dHCP fetal brain
/// meshed at 1.2 mm (1 001 547 tets) simulated for 14 196 steps in 20 min 25 s on this project's
/// 2-core AMD EPYC (AVX2) at 2 threads, setup and 3 snapshot analyses included
/// (../shared/data/README.md): 1 001 547 x 14 196 / 1225 s = 1.16e7.
inline constexpr double kMeasuredTetStepsPerSecond = 1.16e7;

/// As above with all options. Checks first (DataError naming surface.source): at least 4
/// vertices and faces, finite coordinates, indices in range, a closed oriented 2-manifold
/// (check_closed_oriented_manifold). When gmsh cannot build the volume mesh, throws
/// DataError kind "self-intersection" (gmsh's boundary recovery found a segment crossing a
/// facet; the message gives the point when gmsh reports it) or "mesh-failed" (other gmsh
/// errors, message quoted). The result is validated (positive tets, no unused nodes: input
/// vertices that end up in no tet are dropped, the rest renumbered in gmsh node-tag order,
/// which for h <= 0 is the input vertex order followed by the new interior nodes).
TetMesh mesh_surface_interior(const SurfaceMesh& surface, const SurfaceMeshingOptions& opt);

}  // namespace cf
