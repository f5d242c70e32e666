#pragma once
// Host-side setup and run driver of the growth solver (model.md §3-5).
//
// Input: a cf::TetMesh already validated (positive tets), normalised (normalize_mesh) and
// reordered (reorder_for_locality). Setup computes, per node i (internal order):
//   depth[i]  y_i = distance to the reference surface: to the nearest surface VERTEX
//             (nanoflann KD-tree; the references' definition) or, with exact_depth, to the
//             nearest surface TRIANGLE (closest point, Ericson)
//   csn[i]    nearest surface vertex (SurfVertId)
//   gr[i]     core mask in [0, 1] (CoreMask; all 1 when disabled)
//   N0        #S x 3 area-weighted outward unit vertex normals of the reference surface
// and hands the kernel a SolverMesh with node_normal[i] = N0[csn[i]]. With regional growth
// maps (SimConfig::maps, growth_maps.hpp) also alpha_scale[i] / H_scale[i] = the smoothed map
// value at csn[i].
// Units: normalised lengths (largest half-extent 1), model time t.
#include <cstdint>
#include <string>
#include <vector>

#include "host/mesh/surface_mesh.hpp"
#include "host/mesh/tet_mesh.hpp"
#include "host/sim/growth_maps.hpp"
#include "kernels/solver.hpp"

namespace cf {

struct SimConfig {
  /// solver.a defaults to 0 here: "estimate the mesh spacing from the normalised mesh" as
  /// (mean + min surface edge length)/2 (model.md §2); give a > 0 to fix it (the seed code
  /// uses 0.01 whatever the mesh).
  SimConfig() { solver.a = 0.0; }
  SolverParams solver{};     ///< mechanics, growth schedule, contact, scatter variant
  CoreMask core{};           ///< non-growing core (default on, reference values)
  bool exact_depth = false;  ///< y_i to the nearest surface triangle instead of vertex
  /// Midplane: when solver.contact.midplane is set and midplane_auto is true, y_mid is derived
  /// from the reference mesh as (y_min + y_max)/2 (the references add instead of averaging).
  bool midplane_auto = true;
  /// Blow-up guard: a step whose max speed exceeds runaway_cells_per_step * a / dt (a node
  /// moving that many mesh spacings in one step) raises NumericalError.
  real_t runaway_cells_per_step = 0.5;
  /// Regional growth: alpha and H multipliers from surface maps, no-growth mask (none by default).
  GrowthMapsConfig maps{};
};

/// Depth of every node (#N) to the surface and the nearest surface vertex (#N).
/// exact: point-to-triangle distance (candidate triangles from a KD-tree over centroids).
std::vector<real_t> depth_to_surface_for_nodes(const MatX3r& nodes, const TetSurface& surf, bool exact,
                                               std::vector<SurfVertId>* nearest_vertex);

/// What setup derived (for logs and the output file).
struct SimSetupInfo {
  real_t a = 0;              ///< mesh spacing used
  bool a_estimated = false;  ///< a came from the surface edges
  real_t y_mid = 0;          ///< midplane used (when enabled)
  real_t min_depth = 0, max_depth = 0;
  index_t core_nodes = 0;          ///< nodes with gr == 0
  StableStepReport stable{};       ///< stable step from element altitudes
  bool dt_above_stable = false;    ///< dt > stable.dt_cfl (warned)
  bool cortex_unresolved = false;  ///< H(0) < 1.5 a (warned)
  /// Regional maps as read (multiplier ranges over the surface, masked vertices); default
  /// values (ranges 1, 0 masked) without maps.
  bool has_maps = false;
  index_t masked_vertices = 0;
  double alpha_scale_min = 1, alpha_scale_max = 1, H_scale_min = 1, H_scale_max = 1;
};

/// Builds the kernel input from the mesh and its extracted surface.
SolverMesh build_solver_mesh(const TetMesh& mesh, const TetSurface& surf, SimConfig& cfg, SimSetupInfo* info);

/// A growth run: owns the surface and the kernel solver; step() checks for blow-ups.
class Simulation {
 public:
  /// Extracts the surface itself (extract_surface).
  Simulation(const TetMesh& mesh, const SimConfig& cfg);
  Simulation(const TetMesh& mesh, TetSurface surf, const SimConfig& cfg);

  /// Advances n steps. Throws NumericalError naming the step, time, the node (input id) or
  /// element and what to change, on NaN/Inf, runaway speed, or inverted nodal volume.
  void step(int n);

  real_t time() const { return solver_.time(); }
  std::int64_t step_count() const { return solver_.step_count(); }
  real_t dt() const { return solver_.dt(); }
  real_t alpha() const { return cfg_.solver.growth.alpha(time()); }
  real_t H() const { return cfg_.solver.growth.H(time()); }
  index_t inverted_count() const { return solver_.stats().inverted; }
  real_t elastic_energy() { return solver_.elastic_energy(); }
  real_t kinetic_energy() const { return solver_.kinetic_energy(); }
  /// Current node positions (#N x 3, normalised units, internal order).
  MatX3r node_positions() const;
  /// Current positions of the surface vertices (#S x 3), rows follow surface().surf_to_node.
  MatX3r surface_positions() const;
  /// The surface at the current positions (for area / GI).
  SurfaceMesh current_surface() const;

  const TetMesh& mesh() const { return mesh_; }
  const TetSurface& surface() const { return surf_; }
  const SimConfig& config() const { return cfg_; }
  const SimSetupInfo& setup_info() const { return info_; }
  const std::vector<real_t>& depth() const { return depth_; }
  GrowthSolver& solver() { return solver_; }
  const GrowthSolver& solver() const { return solver_; }

 private:
  void check_step_or_throw() const;
  SolverMesh make_solver_mesh();  // fills info_, depth_; called before solver_ is built

  TetMesh mesh_;
  TetSurface surf_;
  SimConfig cfg_;
  SimSetupInfo info_;
  std::vector<real_t> depth_;
  GrowthSolver solver_;
};

}  // namespace cf
