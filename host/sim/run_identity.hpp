#pragma once
// The identity of a growth run: every input that affects the bits of its result, as an ordered
// list of key/value strings, and a hash of that list. Checkpoints and results carry both (as
// h5::RunIdentityRecord, host/output/schema.hpp; docs/hdf5-schema.md §2.1), so a resume can refuse the
// checkpoint of another run naming the keys that differ, and a study can tell whether a member
// file on disk belongs to its current grid point and configuration.
//
// Keys (values are text; numbers in shortest round-trip form, arrays as fnv1a64_hex digests):
//   code.version, code.git_hash                       the program that computes the bits
//   mesh.num_nodes, mesh.num_tets, mesh.nodes, mesh.tets, mesh.tet_domain, mesh.input_ids,
//   mesh.normalization                                the normalised, reordered reference mesh
//   config.<section>.<key>, config.derived.dt         the resolved model (sim_config_to_json)
//   perturbation.a, perturbation.b                    M_ab
//   run.steps, run.snapshot_steps, run.snapshot_nodes what is stepped and stored
//   run.threads                                       only for solver.scatter = thread-buffers
//                                                     (bitwise for a fixed thread count only)
// Not part of it: the checkpoint schedule, progress output, the command line and the verbatim
// configuration text (provenance, not results), and the mesh file's path.
//
// The hash is FNV-1a 64 over "key=value\n" lines, as 16 hex digits: an identity check, not a
// cryptographic one.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "host/output/h5file.hpp"
#include "host/output/schema.hpp"
#include "host/sim/run.hpp"

namespace cf {

struct RunIdentity {
  std::vector<std::pair<std::string, std::string>> entries;  ///< ordered key -> value

  std::string hash() const;
  /// A JSON object {key: value, ...} in entry order.
  std::string to_json() const;
  /// Parses to_json() output; DataError naming `source` when it is not such an object.
  static RunIdentity from_json(const std::string& json, const std::string& source);
  /// What a file stores: {hash(), to_json()}.
  h5::RunIdentityRecord record() const;
  /// The value of `key`, or nullptr.
  const std::string* find(const std::string& key) const;
};

/// Digest of a byte range (FNV-1a 64 over 64-bit words, the tail bytes, then the length), as 16
/// hex digits.
std::string fnv1a64_hex(const void* data, std::size_t bytes);

/// The identity of the run `spec` describes (spec.cfg resolved, as run_simulation uses it).
RunIdentity run_identity(const RunSpec& spec);
/// The same from the parts of a RunSpec (the study: without copying its reference mesh).
RunIdentity run_identity(const TetMesh& mesh, const Normalization& norm, const SimConfig& cfg, double perturb_a,
                         double perturb_b, long long steps, const std::vector<long long>& snapshot_steps,
                         bool snapshot_nodes);

/// "growth.alpha1 (1.829 in <stored_name>, 1.85 in <current_name>), run.steps (...)" for every key
/// that differs or is missing on either side; empty when the entries are equal.
std::string describe_identity_difference(const RunIdentity& stored, const RunIdentity& current,
                                         const std::string& stored_name, const std::string& current_name);

/// The identity file `f` stores (h5::read_run_identity), or nullopt when it stores none (written
/// before cortexfold recorded it). DataError naming the file when run_identity is malformed or
/// run_hash is not its hash (the file was edited).
std::optional<RunIdentity> stored_run_identity(const h5::File& f);

}  // namespace cf
