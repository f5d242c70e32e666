#pragma once
// The simulation result file (`cortexfold simulate --out run.h5`, docs/hdf5-schema.md §2):
// root provenance, /config, /mesh with /mesh/surface, /perturbation, root attribute
// total_steps, one /snapshots/<step> group per saved step (sections in schema.hpp), and the
// /analysis/<step> groups `cortexfold analyze` adds (surface_analysis.hpp).
//
// The run keeps its snapshots in memory and writes the whole file once it is done, so the
// writer takes the mesh and the snapshots by reference (nothing is copied); the reader
// returns one record.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "host/mesh/normalize.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "host/mesh/tet_mesh.hpp"
#include "host/output/h5file.hpp"
#include "host/output/schema.hpp"

namespace cf::h5 {

/// What a result holds besides the mesh and the snapshots.
struct ResultHeader {
  std::string command_line;                   ///< root attribute command_line (provenance)
  std::int64_t omp_threads = 0;               ///< root attribute omp_threads (provenance)
  ConfigText config;                          ///< /config/toml (as given), /config/json (resolved)
  PerturbationRecord perturbation;            ///< /perturbation
  std::int64_t total_steps = 0;               ///< root attribute total_steps: the run's last step
  std::optional<RunIdentityRecord> identity;  ///< root attributes run_hash, run_identity
  std::string input_units;                    ///< /mesh/normalization@input_units; "": the format's
};

/// Writes a whole result in the order provenance, /config, /mesh (+ surface), /perturbation,
/// total_steps, snapshots (ascending as given), run identity (when given). `mesh` in normalised units, unperturbed.
void write_result(File& f, const ResultHeader& h, const TetMesh& mesh, const Normalization& norm,
                  const TetSurface& surface, const std::vector<SnapshotRecord>& snapshots);

/// The input file's frame (docs/hdf5-schema.md §2.2 "Units and frame"), on /mesh/normalization:
/// attributes input_file, input_units ("mm", or "unknown" when the format fixes none) and the
/// dataset rotation [3 x 3] (R of x = c + s R x'). Files written before these were recorded
/// read back as R = I, units "unknown", file = /mesh@source.
struct InputFrame {
  std::string file;
  std::string units = "unknown";
};
/// Writes the frame record (after write_mesh_group) for `norm` and the input `file`; `units`
/// as the user declared them, "" for the unit the file's format fixes (input_length_units).
void write_input_frame(File& f, const Normalization& norm, const std::string& file, const std::string& units = "");
/// Reads it back; the rotation goes into *norm.
InputFrame read_input_frame(const File& f, Normalization* norm);

struct ResultRecord {
  ResultHeader header;    ///< command_line and omp_threads from the provenance attributes
  Provenance provenance;  ///< every root provenance attribute
  StoredMesh mesh;        ///< mesh.norm includes the rotation of the frame record
  InputFrame frame;
  StoredSurface surface;
  std::vector<SnapshotRecord> snapshots;  ///< ascending step
};

/// Reads a whole result (node_positions of the snapshots only with `with_nodes`). DataError
/// naming the file and object when a part is missing or mis-shaped.
ResultRecord read_result(const File& f, bool with_nodes = true);

/// Root attribute total_steps alone.
std::int64_t read_total_steps(const File& f);

/// Attribute diagnostic_status of /snapshots/<step> (result and checkpoint): present only when a
/// per-snapshot diagnostic failed, e.g. "FAILED gi: <reason>" (the failed value is NaN).
void write_diagnostic_status(File& f, std::int64_t step, const std::string& status);
std::optional<std::string> read_diagnostic_status(const File& f, std::int64_t step);

}  // namespace cf::h5
