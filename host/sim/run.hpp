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
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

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
  long long steps = 0;                  ///< total number of steps of the run
  std::vector<long long> snapshot_steps;  ///< steps to snapshot (0 and `steps` are always added)
  std::filesystem::path out;
  std::filesystem::path checkpoint;     ///< "" -> "<out>.ckpt.h5"
  long long checkpoint_every = 0;       ///< steps between checkpoints (0: none by count)
  double checkpoint_seconds = 0;        ///< wall seconds between checkpoints (0: none by time)
  bool resume = true;                   ///< continue from an existing checkpoint of this run
  bool snapshot_nodes = false;          ///< also store every node position in snapshots
  bool quiet = false;
  std::string command_line;
  std::string label = "simulate";       ///< progress-line prefix
};

/// M_ab = diag(a, b, 1/(ab)); UsageError unless a, b > 0 and finite.
Eigen::Matrix3d perturbation_matrix(double a, double b);

/// Steps with snapshots: `requested` plus 0 and `steps`, sorted, unique, within [0, steps].
std::vector<long long> resolve_snapshot_steps(const std::vector<long long>& requested, long long steps);

struct RunSummary {
  long long steps_done = 0;       ///< steps taken by this process (0 when resumed at the end)
  long long resumed_at = -1;      ///< step the checkpoint resumed from, -1 for a fresh start
  double wall_seconds = 0;
  double final_gi = 0;
  long long final_inverted = 0;
};

/// Runs (or resumes) and writes spec.out. Throws NumericalError on blow-up (the last checkpoint
/// is kept), Interrupted on SIGINT/SIGTERM (after writing a checkpoint), IoError/DataError on
/// file problems. Installs the stop-signal handlers.
RunSummary run_simulation(const RunSpec& spec);

/// Default checkpoint path of a result path.
std::filesystem::path default_checkpoint_path(const std::filesystem::path& out);

}  // namespace cf
