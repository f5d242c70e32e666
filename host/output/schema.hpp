#pragma once
// The cortexfold HDF5 layouts (docs/hdf5-schema.md is the reference: every group, dataset,
// shape, dtype, unit and attribute is listed there). host/output/ owns every layout: no code
// outside it names an HDF5 path.
//
// Where things go: one unit per file kind, host/output/<kind>.hpp/.cpp, holding
//   struct <Kind>Record { ... };                      plain data, no analysis/sim types
//   void write_<kind>(File&, const <Kind>Record&);    every path and attribute name of the kind
//   <Kind>Record read_<kind>(const File&);            DataError naming file and object when wrong
// (or section-wise functions when the file is written in parts, e.g. snapshots appended during
// a run), a round-trip test in tests/output/<kind>_test.cpp, and one section of
// docs/hdf5-schema.md. Callers (sim, analysis, study, cli) fill the record from their own types
// and call write/read. Kinds: result.hpp (simulate), checkpoint.hpp, surface_analysis.hpp
// (analyze; also the /A, /B groups of a comparison), comparison.hpp (compare --out),
// study_member.hpp, study_summary.hpp. This header holds the sections several kinds share:
// provenance, config, mesh, snapshots, perturbation, and the XDMF view of a result.
//
// Conventions:
//   - all indices are 0-based int32, in the internal (possibly reordered) numbering;
//     /mesh/node_input_id and /mesh/tet_input_id map them back to the input file's order
//   - positions are stored in normalised units x' = (x - c)/s; the (c, s) of
//     /mesh/normalization convert back: x = c + s x' (input units)
//   - arrays are row-major (#rows x columns as listed)
// HDF5 is not thread-safe here: call these from one thread (see h5file.hpp).
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "host/io/xdmf.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "host/mesh/tet_mesh.hpp"
#include "host/output/h5file.hpp"

namespace cf::h5 {

/// Root attributes: version (cf::kVersion), git_hash (cf::kGitHash), host (gethostname),
/// created_utc ("YYYY-MM-DDTHH:MM:SSZ", now), omp_threads (int64, `omp_threads`),
/// command_line (`command_line` verbatim), hdf5_version ("1.10.8").
void write_provenance(File& f, const std::string& command_line, int omp_threads);

/// The root attributes written by write_provenance, read back.
struct Provenance {
  std::string version, git_hash, host, created_utc, command_line, hdf5_version;
  std::int64_t omp_threads = 0;
};
Provenance read_provenance(const File& f);

/// "/config/toml" and "/config/json": the validated configuration as given (TOML) and as
/// resolved with every default filled in (JSON), both scalar UTF-8 strings.
void write_config(File& f, const std::string& toml_text, const std::string& json_text);

struct ConfigText {
  std::string toml, json;
};
ConfigText read_config(const File& f);

/// The "/mesh" group.
///   mesh.nodes       #N x 3 float64, NORMALISED units (as left by normalize_mesh)
///   mesh.tets        #T x 4 int32 (positive orientation)
///   mesh.node_input_id #N, mesh.tet_input_id #T, mesh.tet_domain #T (int32 each)
///   norm             (c, s) that produced mesh.nodes from the input coordinates
///   surface          optional: the extracted boundary (surface.surface.F are surface-vertex
///                    indices, surface.surf_to_node volume nodes). Its vertex positions are not
///                    stored (they are rows surf_to_node of /mesh/nodes).
/// Throws std::invalid_argument when the arrays are inconsistent (sizes, index ranges).
void write_mesh_group(File& f, const TetMesh& mesh, const Normalization& norm, const TetSurface* surface);

struct StoredMesh {
  TetMesh mesh;        ///< as written (normalised units); mesh.source from the "source" attribute
  Normalization norm;  ///< c, s
};
/// Reads "/mesh" back bit-exactly. Throws DataError naming the file and dataset on missing
/// datasets, wrong shapes, or indices out of range.
StoredMesh read_mesh_group(const File& f);

/// "/mesh/surface" read back.
///   surf_to_node    #V   volume node of each surface vertex        (/mesh/surface/nodes)
///   triangles_local #F x 3 surface-vertex indices, outward CCW     (/mesh/surface/triangles_local)
///   triangles       #F x 3 the same triangles as volume-node indices (/mesh/surface/triangles)
///   face_tet        #F   tet of each triangle (empty when not stored)
struct StoredSurface {
  std::vector<NodeId> surf_to_node;
  MatX3i triangles_local;
  MatX3i triangles;
  std::vector<TetId> face_tet;
};
bool has_surface_group(const File& f);
StoredSurface read_surface_group(const File& f);

/// One snapshot of a run: group "/snapshots/<step, zero-padded to 6 digits>".
/// Quantities are in normalised model units (length unit = s input units; time unit = the
/// model's t in [0, 1]); energies in the model's units (shear modulus x normalised volume).
struct SnapshotRecord {
  std::int64_t step = 0;      ///< time-step index (0 = initial state)
  double t = 0;               ///< model time t = step * dt
  double dt = 0;              ///< time step
  double alpha = 0;           ///< growth parameter alpha(t) of model.md
  double H = 0;               ///< cortical thickness H(t), normalised length
  double elastic_energy = 0;  ///< total elastic energy
  double kinetic_energy = 0;  ///< total kinetic energy sum m v^2 / 2
  std::int64_t inverted = 0;  ///< number of inverted tets (J <= 0 or degenerate branch) at this step
  double area = 0;            ///< outer surface area, normalised units^2
  double volume = 0;          ///< enclosed volume, normalised units^3
  double gi = 0;              ///< gyrification index = area / convex-hull area
  MatX3r surface_positions;   ///< #V x 3, rows follow /mesh/surface/nodes
  MatX3r node_positions;      ///< optional #N x 3 all nodes (0 rows = not stored)
};

/// "/snapshots/000500" for step 500 (7+ digits for steps >= 10^6).
std::string snapshot_group_name(std::int64_t step);
/// Writes (or replaces) one snapshot. When /mesh/surface/nodes exists its length must equal
/// surface_positions.rows() (std::invalid_argument otherwise); likewise node_positions vs
/// /mesh/nodes.
void write_snapshot(File& f, const SnapshotRecord& s);
/// Reads one snapshot (node_positions only when stored and `with_nodes`). DataError when
/// absent, naming the steps that exist.
SnapshotRecord read_snapshot(const File& f, std::int64_t step, bool with_nodes = true);
/// Steps of every snapshot in the file, ascending (empty when there is no /snapshots).
std::vector<std::int64_t> list_snapshots(const File& f);

/// "/perturbation" (result and checkpoint): the anatomy perturbation M_ab = diag(a, b, 1/(ab))
/// applied to the normalised mesh before the run.
///   M, M_inv   /perturbation/M, /perturbation/M_inv, [3 x 3] float64 row-major
///   a, b       attributes of /perturbation (float64)
struct PerturbationRecord {
  double a = 1, b = 1;
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity(), M_inv = Eigen::Matrix3d::Identity();
};
void write_perturbation(File& f, const PerturbationRecord& p);
bool has_perturbation(const File& f);
/// DataError naming the file when /perturbation or one of its parts is missing or mis-shaped.
PerturbationRecord read_perturbation(const File& f);

/// Root attributes run_hash and run_identity of a result or checkpoint: the identity of the run
/// that computed its bits, as host/sim/run_identity.hpp computes it (docs/hdf5-schema.md §2.1).
///   hash   run_hash, 16 hex digits (FNV-1a 64 of the identity's "key=value\n" lines)
///   json   run_identity, a JSON object {key: value, ...} in the identity's order
struct RunIdentityRecord {
  std::string hash, json;
  bool operator==(const RunIdentityRecord&) const = default;
};
void write_run_identity(File& f, const RunIdentityRecord& id);
/// nullopt when the file has no run_hash (written before cortexfold recorded it); DataError
/// naming the file when it has run_hash but not run_identity.
std::optional<RunIdentityRecord> read_run_identity(const File& f);
/// Root attribute run_hash alone (results, checkpoints and member analyses carry it), nullopt
/// when absent.
std::optional<std::string> read_run_hash(const File& f);

/// The XDMF 3 view of a complete result (docs/hdf5-schema.md §2.6), for cf::write_xdmf
/// (host/io/xdmf.hpp), which writes it next to the file. Entities, each one temporal collection
/// whose grids keep the entity's name at every step:
///   "surface"  per snapshot (ascending step): Triangle topology /mesh/surface/triangles_local
///              over /snapshots/<step>/surface_positions; node attributes: every per-vertex
///              texture of /analysis/<step>/textures (A1, A1_curv, A2, <name>_smoothed) when
///              `cortexfold analyze` has run
///   "volume"   per snapshot that stored node_positions (`simulate --snapshot-nodes`): Tetrahedron
///              topology /mesh/tets over /snapshots/<step>/node_positions, cell attribute
///              tet_domain; with no snapshot at all, one step at t = 0 over /mesh/nodes
/// Positions are the stored ones (normalised units; `comment` states the map to input units).
/// DataError naming the file and dataset when a referenced dataset has the wrong rank.
struct ResultXdmf {
  std::vector<XdmfEntity> entities;
  std::string comment;
};
ResultXdmf result_xdmf(const File& f);

/// A vector's values as a std::vector (what File::write takes), and a one-dimensional float64
/// dataset back as a vector (DataError naming the file and dataset when it is not 1-D).
std::vector<double> to_std_vector(const Eigen::VectorXd& v);
Eigen::VectorXd read_vector(const File& f, const std::string& path);

/// The values of dataset `path` when there are exactly n of them (any shape); DataError
/// "h5-schema" naming the file and dataset otherwise: "<path> has k values, expected n<note>".
std::vector<double> read_double_n(const File& f, const std::string& path, std::size_t n, const std::string& note = "");
std::vector<std::int32_t> read_int32_n(const File& f, const std::string& path, std::size_t n,
                                       const std::string& note = "");

}  // namespace cf::h5
