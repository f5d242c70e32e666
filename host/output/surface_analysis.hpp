#pragma once
// The spectral analysis of one closed surface (docs/hdf5-schema.md §3): the group written for
// every analysed snapshot of a result (`cortexfold analyze`: /analysis/<step>) and for both
// surfaces of a comparison (`cortexfold compare --out`: /A and /B, comparison.hpp).
//
// Layout of a group G (all per-vertex arrays in the surface's vertex order; #V vertices, k
// eigenpairs):
//   G attributes           source, status (strings); area, volume, hull_area,
//                          gyrification_index (float64); degenerate_triangles,
//                          clamped_triangles (int64)
//   G/textures/A1, A1_curv, A2          [#V] float64 raw textures
//   G/textures/<texture>_smoothed       [#V] float64, attributes T (float64), steps (int64)
//   G/textures/SI, CV [#V] float64 shape index, curvedness; SD [#V] float64 sulcal depth (when
//                          computed); G/wavelength/power [l_max + 1] float64, attributes of
//                          G/wavelength: status (string); degree, l_min, l_max (int64);
//                          radius, wavelength, band_rms (float64) (fold descriptors,
//                          host/analysis/descriptors.hpp; absent from files written before them)
//   G/eigen/values [k], G/eigen/vectors [#V x k] float64; attributes of G/eigen: mass,
//                          backend (strings); shift, tol, max_residual, orthonormality_error,
//                          lambda0_ratio (float64); n_requested (int64)
//   G/sphere/nodal_domains [u1..u_last] int32, selected [3] int32, signs [3] int32,
//                          corr [3] float64, coords [#V x 3] float64 (only when the map exists);
//                          attributes of G/sphere: status (string); flipped, gate_passed
//                          (int64); flipped_area_fraction, degree, min_spherical_area,
//                          max_spherical_area (float64)
// /analysis/<step> adds the int64 attribute mapped_back; a snapshot whose surface the input
// checks refused gets a group holding only status = "INPUT: <reason>".
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "host/mesh/tet_mesh.hpp"
#include "host/output/h5file.hpp"

namespace cf::h5 {

struct SurfaceAnalysisRecord {
  std::string source;  ///< the surface's file or description
  std::string status;  ///< "OK", "EIGEN", "NODAL", "GATE"
  double area = 0, volume = 0, hull_area = 0, gyrification_index = 0;
  std::int64_t degenerate_triangles = 0, clamped_triangles = 0;

  Eigen::VectorXd a1, a1_curv, a2;   ///< #V raw textures (radians, 1/length, 1/length)
  std::string texture;               ///< the smoothed texture's name: A1, A1curv or A2
  Eigen::VectorXd texture_smoothed;  ///< #V
  /// Fold descriptors: #V each, or 0 entries = not stored (SD without a hull; older files).
  Eigen::VectorXd sd, si, cv;
  bool has_wavelength = false;  ///< G/wavelength present
  std::string wavelength_status;
  std::int64_t wavelength_degree = 0, wavelength_l_min = 0, wavelength_l_max = 0;
  double wavelength_radius = 0, wavelength = 0, wavelength_band_rms = 0;
  Eigen::VectorXd wavelength_power;  ///< P(l), l = 0..l_max
  double smooth_time = 0;            ///< T, length^2 (attribute T)
  std::int64_t smooth_steps = 0;     ///< attribute steps

  Eigen::VectorXd eigenvalues;   ///< k
  Eigen::MatrixXd eigenvectors;  ///< #V x k
  std::string mass;              ///< "consistent" or "lumped"
  double shift = 0, tol = 0;
  std::int64_t n_requested = 0;
  std::string backend;
  double max_residual = 0, orthonormality_error = 0, lambda0_ratio = 0;

  std::vector<std::int32_t> nodal_domains;  ///< nodal domain count of u1..u_last
  std::array<std::int32_t, 3> selected = {0, 0, 0};
  std::array<std::int32_t, 3> signs = {1, 1, 1};
  std::array<double, 3> corr = {0, 0, 0};
  MatX3r sphere;  ///< #V x 3 spherical map, 0 rows = not stored
  std::string sphere_status;
  std::int64_t flipped = 0;
  double flipped_area_fraction = 0, degree = 0, min_spherical_area = 0, max_spherical_area = 0;
  bool gate_passed = false;
};

/// Writes group `group` (absolute, e.g. "/A"). std::invalid_argument when the per-vertex
/// arrays disagree in length (#V is the length of a1).
void write_surface_analysis(File& f, const std::string& group, const SurfaceAnalysisRecord& r);
/// Reads group `group` back. DataError naming the file and object when a part is missing.
SurfaceAnalysisRecord read_surface_analysis(const File& f, const std::string& group);

/// Why a snapshot has no analysis: the input checks refused its surface (status "INPUT: ...")
/// or a computation failed on it, e.g. the convex hull (status "NUMERICAL: ...").
enum class RefusalKind { Input, Numerical };

/// One /analysis/<step> group of a result.
struct SnapshotAnalysisRecord {
  std::int64_t step = 0;
  std::optional<SurfaceAnalysisRecord> analysis;  ///< absent when the input checks refused the surface
  bool mapped_back = false;                       ///< positions mapped back by M_ab^-1 (with analysis)
  std::string refused;                            ///< why the surface was refused (without analysis)
  RefusalKind refusal_kind = RefusalKind::Input;  ///< with `refused`
  /// The group's status attribute: analysis->status, or "INPUT: " / "NUMERICAL: " + refused.
  std::string status() const;
};

/// "/analysis/000100" for step 100 (same digits as the snapshot group).
std::string snapshot_analysis_group(std::int64_t step);
bool has_snapshot_analysis(const File& f, std::int64_t step);
/// Steps with an /analysis/<step> group, ascending.
std::vector<std::int64_t> list_snapshot_analyses(const File& f);
void write_snapshot_analysis(File& f, const SnapshotAnalysisRecord& r);
SnapshotAnalysisRecord read_snapshot_analysis(const File& f, std::int64_t step);
/// Deletes /analysis/<step> (before it is recomputed). IoError naming the file when HDF5 fails.
void remove_snapshot_analysis(File& f, std::int64_t step);

/// Why the existing /analysis/<step> group cannot be kept for a request, or "" when it can: a
/// status other than OK (a failed analysis is retried), or options other than those recorded
/// with it (smoothed texture and its time T, mass, eigenpairs requested, mapping back).
std::string stale_snapshot_analysis_reason(const File& f, std::int64_t step, const std::string& texture, double T,
                                           const std::string& mass, std::int64_t eigenpairs, bool mapped_back);

}  // namespace cf::h5
