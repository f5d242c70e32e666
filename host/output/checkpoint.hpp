#pragma once
// The checkpoint file of a run (`<out>.ckpt.h5`, docs/hdf5-schema.md §4):
//   /checkpoint/x, /checkpoint/v   [#N x 3] float64, internal node order, normalised units
//   /checkpoint attributes         t, dt (float64), step, num_nodes, num_tets (int64),
//                                  config_json (string: the resolved configuration),
//                                  total_steps (int64, written by the run driver)
//   root attributes                run_hash, run_identity (strings, as in the result)
//   /perturbation                  as in the result (schema.hpp)
//   /snapshots/<step>              every snapshot taken so far (schema.hpp)
// A checkpoint is rewritten whole each time (File::create + commit), never edited. x and v
// are passed by reference to the writer: they are the solver's own arrays.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "host/output/h5file.hpp"
#include "host/output/schema.hpp"

namespace cf::h5 {

/// The scalars of the /checkpoint group.
struct CheckpointState {
  double t = 0;           ///< model time
  std::int64_t step = 0;  ///< steps done
  double dt = 0;          ///< time step the run uses
  std::int64_t num_nodes = 0, num_tets = 0;
  std::string config_json;  ///< resolved configuration (sim_config_to_json)
  /// Root attributes run_hash, run_identity: written by write_checkpoint (when given), read by
  /// read_checkpoint_state (when stored).
  std::optional<RunIdentityRecord> identity;
};

/// The /checkpoint group alone: x, v (#N x 3 each, row-major) and the state's attributes.
void write_checkpoint_state(File& f, const CheckpointState& s, const std::vector<double>& x,
                            const std::vector<double>& v);

/// A whole checkpoint file: the /checkpoint group, /perturbation, the total_steps attribute
/// of /checkpoint, the snapshots, then the run identity.
void write_checkpoint(File& f, const CheckpointState& s, const std::vector<double>& x, const std::vector<double>& v,
                      const PerturbationRecord& perturbation, std::int64_t total_steps,
                      const std::vector<SnapshotRecord>& snapshots);

struct CheckpointRecord {
  CheckpointState state;
  std::vector<double> x, v;                        ///< as stored (#N x 3 row-major)
  std::optional<std::int64_t> total_steps;         ///< absent in a bare /checkpoint group
  std::optional<PerturbationRecord> perturbation;  ///< absent in a bare /checkpoint group
  std::vector<SnapshotRecord> snapshots;           ///< ascending step (with node_positions)
};

/// The /checkpoint group (state, x, v, total_steps when stored). DataError "not-a-checkpoint"
/// naming the file when there is no /checkpoint group, "checkpoint-mismatch" when x or v is
/// not [num_nodes x 3].
CheckpointRecord read_checkpoint_state(const File& f);
/// Everything: read_checkpoint_state plus /perturbation (when stored) and the snapshots.
CheckpointRecord read_checkpoint(const File& f);

}  // namespace cf::h5
