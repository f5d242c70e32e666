#pragma once
// The explicit growth solver of model.md §3-5 (kernel side: no I/O, no logging, no host/).
//
// State (N nodes, T tets; "schedule order" = the element order of the scatter schedule,
// identical to the input order except for ElementColoured):
//   per tet (schedule order), precomputed once:
//     tets_   T x 4   node ids, row-major
//     a0inv_  9 x T   A0^{-1} component-major: a0inv_[(3 r + c) T + e] = (A0^{-1})_{rc},
//                     A0 = [X1-X0, X2-X0, X3-X0]
//     v0_     T       rest volume det(A0)/6 > 0
//     nrm_    3 x T   growth normal n_e (unit), component-major
//     ybar_, grbar_ T mean depth / mean core mask of the 4 nodes; with an H map ybar_ is the
//                     mean depth divided by the mean H multiplier of the 4 nodes
//     alpha_scale_  T mean alpha multiplier of the 4 nodes (regional alpha map; empty without)
//   per tet, per step: g_ (tangential growth factor), gm_ (cortex indicator)
//   per node: x_, v_ N x 3 row-major; f_, vn_, vn0_ (force, current / grown reference nodal
//             volume) in two buffers (the step zeroes the next step's buffer in its node update,
//             which saves a barrier); jn_ = vn_/vn0_; gr_ (core mask)
// Sign conventions: f is the force ON the node (f = -dE/dx); tets positive (det A0 > 0).
//
// Per step (one OpenMP parallel region; each phase a member function running orphaned `omp for`
// loops inside it, barriers only between dependent phases; run_step_region lists them):
//   StepPhase::Volumes  per colour: elements v_e, g_e, gm_e, scatter v_e/4, V0g_e/4 -> vn, vn0
//   StepPhase::NodalJ   nodes: J_i = vn/vn0
//   StepPhase::Contact  contact pair forces (needs vn0 for masses; no barrier after it)
//   StepPhase::Forces   per colour: elements F = A A0^-1 G^-1, Ja = mean J of the 4 nodes,
//                       P (both branches), forces [f1 f2 f3] = -V0g P Ar^-T, f0 = -(f1+f2+f3)
//   StepPhase::Contact  contact sums into f
//   StepPhase::Update   nodes: semi-implicit Euler v += (f - gamma Vn0 v)/(rho Vn0) dt,
//                       x += v dt, blow-up checks, zero the other buffer
//   StepPhase::Rebuild  (between steps, when flagged) contact list rebuild
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "kernels/contact.hpp"
#include "kernels/growth_law.hpp"
#include "kernels/laws.hpp"
#include "kernels/schedule.hpp"
#include "kernels/types.hpp"

namespace cf {

/// Instruction set of the element kernels (all give the same bits).
enum class KernelIsa { Baseline, Avx2, Avx512 };
/// "baseline", "avx2", "avx512".
const char* kernel_isa_name(KernelIsa isa);

struct SolverParams {
  MaterialParams law{};  ///< neo-Hookean, K = 5, eps = 0.1
  /// Shear moduli of every law: mu(gm) = mu_white + (mu_gray - mu_white) gm (ShearModulus).
  real_t mu_gray = 1.0;     ///< shear modulus of the cortex (gm = 1)
  real_t mu_white = 1.167;  ///< shear modulus of the white matter (gm = 0)
  real_t rho = 0.01;        ///< density
  real_t gamma = 0.5;       ///< damping coefficient (force -gamma Vn0 v)
  real_t a = 0.01;          ///< mesh spacing (contact lengths, dt)
  real_t dt_factor = 0.05;  ///< c in dt = c a sqrt(rho/K)
  real_t dt = 0.0;          ///< > 0 overrides the formula
  GrowthLaw growth{};
  GrowthMode growth_mode = GrowthMode::Tangential;
  ContactParams contact{};
  ScatterVariant scatter = ScatterVariant::BlockColoured;
  index_t block_size = 2048;  ///< tets per block (block colouring / uncoloured variants)
  index_t chunk = 64;         ///< tets per block of one colour (element colouring)
  /// Use the AVX-512 build of the element kernels when the CPU has it (same bits as the
  /// baseline build: neither contracts to FMA).
  bool allow_avx512 = true;
  /// Use the AVX2 build (no FMA) when AVX-512 is not used and the CPU has AVX2 (same bits).
  bool allow_avx2 = true;
  /// Threads used = min(omp_get_max_threads(), max(1, T / min_tets_per_thread)); 0 = no
  /// limit. A step has 2 x colours + 3 barriers; docs/solver.md has the measurements this
  /// default comes from. Results do not depend on it (deterministic variants).
  index_t min_tets_per_thread = 20000;

  real_t time_step() const;
};

/// Kernel-side input (host/sim fills it from a validated, normalised, reordered TetMesh).
struct SolverMesh {
  std::vector<real_t> x0;             ///< #N x 3 rest positions (row-major)
  std::vector<index_t> tets;          ///< #T x 4, positive signed volume
  std::vector<real_t> depth;          ///< #N  y_i distance to the surface
  std::vector<real_t> gr;             ///< #N  core mask in [0, 1]
  std::vector<real_t> node_normal;    ///< #N x 3  N0[csn_i], unit outward normal of the nearest surface vertex
  std::vector<index_t> surf_to_node;  ///< #S  volume node of each surface vertex
  std::vector<index_t> surf_faces;    ///< #F x 3 surface-vertex ids, outward (ccw from outside)
  /// Regional growth (growth_law.hpp; host/sim/growth_maps.hpp fills them): per node the
  /// multiplier of alpha(t) (>= 0) and of H(t) (> 0), or empty for none. Empty arrays select
  /// the code path of a solver without maps (bitwise the same results).
  std::vector<real_t> alpha_scale;  ///< #N or empty
  std::vector<real_t> H_scale;      ///< #N or empty
};

/// Counters of the last force evaluation / step.
struct StepStats {
  index_t inverted = 0;    ///< tets with det F <= 0
  index_t degenerate = 0;  ///< tets in the invertible (SVD) branch (includes inverted)
  index_t nonfinite = 0;   ///< nodes whose x or v is NaN/Inf after the update
  real_t max_speed = 0;    ///< max |v|
  real_t min_nodal_J = 0;  ///< min Vn/Vn0 (<= 0: nodal volume inverted)
  bool contact_rebuilt = false;
};

/// The phases of a step (see the header comment); they index PhaseTimes.
enum class StepPhase { Volumes, NodalJ, Forces, Contact, Update, Rebuild };
inline constexpr int kNumStepPhases = 6;

/// Accumulated wall time per phase (seconds, measured by the master thread at barriers).
struct PhaseTimes {
  std::array<double, kNumStepPhases> seconds{};
  double& operator[](StepPhase p) { return seconds[static_cast<std::size_t>(p)]; }
  double operator[](StepPhase p) const { return seconds[static_cast<std::size_t>(p)]; }
  double total() const {
    double t = 0;
    for (double s : seconds) t += s;
    return t;
  }
};

/// Worst element for the explicit stable step: CFL with the smallest altitude.
struct StableStepReport {
  real_t min_altitude = 0;  ///< min over tets of 3 V / (largest face area)
  index_t tet = -1;         ///< input tet id of the minimum
  real_t dt_cfl = 0;        ///< min_altitude / sqrt((K + 4/3 max mu) / rho)
};

/// Memory the solver will hold for a mesh of `nodes` nodes, `tets` tets and
/// `surface_vertices` surface vertices with the default settings (block-coloured scatter,
/// contact on), in bytes: element data 16 (ids) + 72 (A0^-1) + 8 (V0) + 24 (n) + 16 (ybar,
/// grbar) + 16 (g, gm) + 4 (schedule permutation) per tet, 144 per node (x, v,
/// double-buffered f, Vn, Vn0, J, gr),
/// 89 per surface vertex plus 64 per proximity pair (contact lists). The pair count is
/// estimated as kEstimatedPairsPerSurfVert per surface vertex (measured on gmsh ellipsoids and
/// the shared brain meshes: docs/solver.md); it matches state_bytes() within ~20 %. Thread
/// buffers (ThreadBuffers variant: 40 bytes per node and thread) are not included.
inline constexpr double kEstimatedPairsPerSurfVert = 2.0;
size64_t estimate_solver_bytes(index_t nodes, index_t tets, index_t surface_vertices);

class GrowthSolver {
 public:
  GrowthSolver(const SolverMesh& mesh, const SolverParams& params);

  /// Advances up to n steps; stops early (returning the steps done) after a step whose stats
  /// show a blow-up: non-finite node, or min nodal J <= 0. stats() then describes that step.
  int step(int n = 1);
  /// Evaluates nodal volumes, J, element and contact forces at the current x and t, without
  /// moving nodes (fills f(), stats().inverted/degenerate).
  void compute_forces();

  // ---- state ----
  index_t num_nodes() const { return nn_; }
  index_t num_tets() const { return nt_; }
  real_t time() const { return t_; }
  std::int64_t step_count() const { return steps_; }
  real_t dt() const { return dt_; }
  const std::vector<real_t>& x() const { return x_; }        ///< #N x 3
  const std::vector<real_t>& v() const { return v_; }        ///< #N x 3
  const std::vector<real_t>& f() const { return f_[cur_]; }  ///< #N x 3, last evaluation
  const std::vector<real_t>& nodal_J() const { return jn_; }
  const std::vector<real_t>& nodal_volume0() const { return vn0_[cur_]; }  ///< grown reference Vn0
  /// Per-tet growth factor g and cortex indicator gm of the last evaluation, input tet order.
  std::vector<real_t> growth_factor_per_tet() const;
  std::vector<real_t> cortex_indicator_per_tet() const;
  const StepStats& stats() const { return stats_; }
  const PhaseTimes& phase_times() const { return times_; }
  void reset_phase_times() { times_ = {}; }
  const SolverParams& params() const { return p_; }
  /// Instruction set of the element kernels in use, and its name ("avx512", "avx2", "baseline").
  KernelIsa isa() const { return isa_; }
  const char* kernel_isa() const { return kernel_isa_name(isa_); }
  const ElemSchedule& schedule() const { return sched_; }
  const ContactState& contact() const { return contact_; }
  /// Tets in schedule order (#T x 4), for checking the colouring.
  const std::vector<index_t>& tets_in_schedule_order() const { return tets_; }

  /// Restores a state (checkpoint restart / tests): x, v (#N x 3), t, step counter. Contact
  /// lists are rebuilt at x.
  void set_state(const std::vector<real_t>& x, const std::vector<real_t>& v, real_t t, std::int64_t steps);

  // ---- diagnostics (deterministic sums in fixed order) ----
  /// Elastic energy consistent with the forces: sum_e V0g W_dev(F_e) of the law (extrapolated below eps)
  /// + sum_i K/2 Vn0_i (J_i - 1)^2, at the current x and t.
  real_t elastic_energy();
  /// Sum_i 1/2 rho Vn0_i |v_i|^2 (Vn0 of the last evaluation).
  real_t kinetic_energy() const;
  StableStepReport stable_step() const;
  /// Bytes held by the solver state (element, node, schedule and contact arrays).
  size64_t state_bytes() const;

 private:
  struct StepContext;     // what every phase of one evaluation reads (solver.cpp)
  struct ScatterTargets;  // nodal arrays one thread's element kernels add into
  void run_step_region(bool update);
  StepContext make_step_context(bool update);
  // the phases, called by every thread of the step's parallel region
  ScatterTargets scatter_targets_for_thread(const StepContext& c);
  void zero_buffers_for_nodes(const StepContext& c);
  void volumes_for_elems(const StepContext& c, const ScatterTargets& out);
  void reduce_thread_volumes_for_nodes(const StepContext& c);
  void nodal_j_for_nodes(const StepContext& c);
  void contact_pair_forces_for_surf_verts(const StepContext& c);
  void forces_for_elems(const StepContext& c, const ScatterTargets& out);
  void reduce_thread_forces_for_nodes(const StepContext& c);
  void contact_forces_for_surf_verts(const StepContext& c);
  void update_for_nodes(const StepContext& c);
  void moved_check_for_surf_verts(StepContext& c);
  // after the region
  void finish_step(StepContext& c);
  int threads_for_run() const;

  SolverParams p_;
  KernelIsa isa_ = KernelIsa::Baseline;
  index_t nn_ = 0, nt_ = 0;
  real_t dt_ = 0, t_ = 0;
  std::int64_t steps_ = 0;
  ElemSchedule sched_;
  // per tet (schedule order)
  std::vector<index_t> tets_;
  std::vector<real_t> a0inv_, v0_, nrm_, ybar_, grbar_, g_, gm_;
  std::vector<real_t> alpha_scale_;  // empty: no regional alpha map
  // per node; f_, vn_, vn0_ double-buffered: [cur_] holds the last evaluation
  std::vector<real_t> x_, v_, jn_, gr_;
  std::vector<real_t> f_[2], vn_[2], vn0_[2];
  int cur_ = 0;
  bool next_zeroed_ = false;  // buffer [cur_ ^ 1] is all zero
  // per block counters, per thread partials, thread buffers (ThreadBuffers variant)
  std::vector<index_t> blk_inv_, blk_deg_;
  std::vector<real_t> thr_vmax_, thr_jmin_;
  std::vector<index_t> thr_bad_;
  std::vector<real_t> tbuf_;  // nthreads x 5N: [vn | vn0 | f(3N)]
  int tbuf_threads_ = 0;
  ContactState contact_;
  StepStats stats_;
  PhaseTimes times_;
};

}  // namespace cf
