#pragma once
// The run driver shared by `cortexfold simulate` and the study: perturbation, stepping with
// snapshots, periodic and on-signal checkpoints, resume, progress, and the atomic HDF5 result.
//
// Files of one run:
//   out          the result (docs/hdf5-schema.md): written once, at the end, atomically; a file
//                at this path with complete=1 means the run finished
//   checkpoint   "<out>.ckpt.h5" unless given: /checkpoint (x, v, t, step), the snapshots taken
//                so far, and /perturbation; rewritten atomically every checkpoint_every steps,
//                every checkpoint_seconds of wall time, and on SIGINT/SIGTERM; removed when the
//                result is committed. Resuming from it reproduces the uninterrupted run bit for
//                bit (the solver state is (x, v, t) plus deterministic functions of the mesh).
//                Both files carry the run's identity (root attributes run_hash, run_identity;
//                host/sim/run_identity.hpp): a checkpoint of another run is never resumed.
#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "host/core/memory_limit.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/tet_mesh.hpp"
#include "host/sim/sim_config.hpp"

namespace cf {

struct RunSpec {
  /// Validated, normalised and reordered reference mesh (NOT perturbed).
  TetMesh mesh;
  Normalization norm;
  SimConfig cfg;
  std::string config_toml;  ///< the configuration as given (recorded verbatim)
  /// Perturbation M_ab = diag(a, b, 1/(ab)) (seed paper eq. 7), applied to the normalised
  /// nodes about their mean (the origin after normalisation) before anything is derived from
  /// them (depth, normals, core mask): the member simulates the deformed anatomy B_ab.
  double perturb_a = 1.0, perturb_b = 1.0;
  long long steps = 0;                    ///< total number of steps of the run
  std::vector<long long> snapshot_steps;  ///< steps to snapshot (0 and `steps` are always added)
  std::filesystem::path out;
  std::filesystem::path checkpoint;  ///< "" -> "<out>.ckpt.h5"
  long long checkpoint_every = 0;    ///< steps between checkpoints (0: none by count)
  double checkpoint_seconds = 0;     ///< wall seconds between checkpoints (0: none by time)
  bool resume = true;                ///< continue from an existing checkpoint of this run
  /// A checkpoint whose run identity (host/sim/run_identity.hpp) differs from this run's: false
  /// refuses to resume it (UsageError naming the differing keys), true warns and starts over
  /// (the study: a member's checkpoint left from before its configuration was edited).
  bool restart_foreign_checkpoint = false;
  bool snapshot_nodes = false;  ///< also store every node position in snapshots
  bool quiet = false;
  std::string command_line;
  std::string input_units;         ///< the mesh file's length unit as declared (--input-units); "": the format's
  std::string label = "simulate";  ///< progress-line prefix
  /// "" or where to keep this run's ProgressStatus (host/core/progress.hpp): written after the
  /// first steps and then every 2 s, removed with the checkpoint when the result is committed.
  std::filesystem::path progress_file;
  /// Memory the run may use (parse_memory_limit syntax: "512M", "8G", "off"); "" = the
  /// CORTEXFOLD_MEMORY_LIMIT environment variable, else the machine's available memory.
  std::string memory_limit;
};

// ---- Memory estimate (checked before anything large is allocated) ----

/// Peak memory of one run in bytes, from the sizes alone. Components (N nodes, T tets, S
/// surface vertices, F surface faces; sizes of the containers in host/mesh, host/sim and
/// kernels/solver.hpp):
///   solver     estimate_solver_bytes(N, T, S): element, node and contact state of the kernel
///   host       3 TetMesh copies (the reference, the perturbed copy, Simulation's own) at
///              28 N + 24 T + 12 F each; 2 TetSurface copies at 4 N + 52 S + 16 F; depth 8 N;
///              the SolverMesh handed to the solver's constructor (64 N + 16 T + 4 S + 12 F,
///              alive while the solver state is built); the largest output buffer
///              max(24 N, 16 T) while the result is written
///   snapshots  the snapshot records held until the result is written: per snapshot 24 S
///              (surface positions), plus 24 N with snapshot_nodes
/// Not included: the executable and its libraries, OpenMP thread stacks, HDF5's caches, and
/// the study's spectral analysis (run after the simulations, on surfaces of S vertices).
struct RunMemoryEstimate {
  size64_t solver = 0, host = 0, snapshots = 0;
  size64_t total() const { return solver + host + snapshots; }
};
RunMemoryEstimate estimate_run_memory(index_t nodes, index_t tets, index_t surface_vertices, index_t surface_faces,
                                      std::size_t num_snapshots, bool snapshot_nodes);

/// "1.23 GiB", "456 MiB", "789 KiB", "12 B".
std::string format_bytes(size64_t bytes);
/// One line: "estimated memory 1.2 GiB (solver ..., mesh and setup ..., N snapshots ...); limit ...".
std::string describe_run_memory(const RunMemoryEstimate& est, std::size_t num_snapshots, const MemoryLimit& limit);
/// Throws DataError (kind "memory") when the limit is enforced and est.total() exceeds it; the
/// message names `what` (the mesh), the estimate, the limit and how to change them.
void check_run_memory(const RunMemoryEstimate& est, const MemoryLimit& limit, const std::string& what);

/// M_ab = diag(a, b, 1/(ab)); UsageError unless a, b > 0 and a, b, 1/(ab) are all within
/// [1e-3, 1e3] (finite, no overflow of a*b).
Eigen::Matrix3d perturbation_matrix(double a, double b);

/// Steps with snapshots: `requested` plus 0 and `steps`, sorted, unique. UsageError naming the
/// step when one is negative or after `steps` (a snapshot that would never be taken).
std::vector<long long> resolve_snapshot_steps(const std::vector<long long>& requested, long long steps);

// ---- Run length (checked before the run starts) ----

/// Longest run accepted, in steps: 10^4 times the 10^5 steps of a typical run to t = 1, and far
/// below where step counts or t = step * dt lose integer precision.
inline constexpr long long kMaxRunSteps = 1'000'000'000;
/// Largest work accepted, steps x tets: 10^15 tet-steps take about 1.6 CPU-years at the
/// solver's 2e7 tet-steps per CPU-second (docs/solver.md: 8 to 20 M).
inline constexpr double kMaxRunTetSteps = 1e15;
inline constexpr double kTetStepsPerCpuSecond = 2e7;

/// Steps to reach model time t_end: ceil(t_end/dt - 1e-9). UsageError naming `what` ("--t-end"),
/// t_end, dt and the step count when t_end is not a finite time > 0 or the count exceeds
/// kMaxRunSteps (never an overflowed integer).
long long steps_to_time(double t_end, double dt, const std::string& what);
/// UsageError with the numbers (steps, dt, model time, tets, tet-steps, CPU time) when `steps`
/// exceeds kMaxRunSteps or steps x tets exceeds kMaxRunTetSteps.
void check_run_length(long long steps, index_t tets, double dt);

struct RunSummary {
  long long steps_done = 0;   ///< steps taken by this process (0 when resumed at the end)
  long long resumed_at = -1;  ///< step the checkpoint resumed from, -1 for a fresh start
  double wall_seconds = 0;
  double final_gi = 0;
  long long final_inverted = 0;
  long long failed_diagnostics = 0;  ///< snapshots stored with a failed diagnostic (GI = NaN)
};

/// Runs (or resumes) and writes spec.out. Throws NumericalError on blow-up (the last checkpoint
/// is kept), Interrupted on SIGINT/SIGTERM (after writing a checkpoint), IoError/DataError on
/// file problems, UsageError when an output path is refused (check_output_paths) or the
/// checkpoint belongs to another run. Installs the stop-signal handlers. Removes temporaries of
/// dead writers of spec.out and the checkpoint first. A failed per-snapshot diagnostic (the
/// convex hull behind GI) does not end the run: the snapshot is stored with GI = NaN and the
/// reason in its diagnostic_status attribute, a warning is logged, and failed_diagnostics counts it.
RunSummary run_simulation(const RunSpec& spec);

/// Default checkpoint path of a result path.
std::filesystem::path default_checkpoint_path(const std::filesystem::path& out);

}  // namespace cf
