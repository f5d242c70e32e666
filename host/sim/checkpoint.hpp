#pragma once
// Checkpoints of a growth run: the dynamic state (x, v as #N x 3 float64 row-major, internal
// node order; t; step) plus what must match on resume (node and tet counts, dt, the resolved
// config JSON). Written atomically through cf::h5::File (temp + rename). Resuming restores the
// state bit-exactly: every other quantity is a function of (x, v, t) and the mesh, and contact
// lists rebuilt at the restored x give the same active pairs (docs/solver.md), so a resumed
// run reproduces the uninterrupted one bit for bit.
//
// Layout: host/output/checkpoint.hpp (docs/hdf5-schema.md §4).
#include <filesystem>

#include "host/output/checkpoint.hpp"
#include "host/output/h5file.hpp"
#include "host/sim/simulation.hpp"

namespace cf {

/// The state the /checkpoint group stores, taken from sim (x, v are sim.solver().x(), v()).
h5::CheckpointState checkpoint_state(const Simulation& sim);

/// A file holding the /checkpoint group alone (the run driver writes whole checkpoints with
/// h5::write_checkpoint: the group, its snapshots, perturbation and run identity).
void write_checkpoint(const std::filesystem::path& path, const Simulation& sim);

/// Restores x, v, t, step into sim. Throws DataError naming the file when the checkpoint does
/// not belong to this mesh (node/tet counts) or dt differs (a different config).
void read_checkpoint(const std::filesystem::path& path, Simulation& sim);
/// The same from an open file.
void read_checkpoint_group(const h5::File& f, Simulation& sim);

}  // namespace cf
