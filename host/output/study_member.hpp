#pragma once
// The study member analysis file <out>/members/<name>.analysis.h5 (docs/hdf5-schema.md, "study
// member analysis"): per snapshot step of one grid member (a, b), the affine drift against the
// reference member, the gyrification index, and per texture the spectral comparison with the
// reference (correlations, status, chosen eigenfunctions, map quality); optionally the data the
// figures need (the member's last surface, the reference's eigenfunctions).
//
// Layout (every array row-major, one entry per snapshot step s unless said otherwise):
//   /render/...            optional figure data, written first in the order of the snapshot it
//                          comes from (the member surface before the eigenfunctions of the
//                          same step):
//     /render/positions    float64 [nv, 3]  member surface mapped back by M_ab^-1
//     /render/texture      float64 [nv]     its smoothed texture; attribute /render@texture
//     /render/eigen/{smooth,folded}/eigenvectors float64 [6, nv]  u1..u6 of the reference
//     /render/eigen/{smooth,folded}/positions    float64 [nv, 3]
//     /render/eigen/{smooth,folded}/selected     int32 [3]; attribute step (int64)
//   /steps int64 [ns]; /frob, /frob_A, /norm_b, /gi float64 [ns]
//   /wavelength, /wavelength_degree float64 [ns]   only with [analysis] wavelength
//   /<texture>/corr, corr_area, corr_rev, corr_rev_area, flipped_area_fraction, degree float64 [ns]
//   /<texture>/status int32 [ns] (ComparisonStatus codes), /<texture>/selection int32 [ns, 3]
//   /detail_json           string: a JSON array, one object per (step, texture)
//   attributes /@a, /@b (float64), /@run_hash, /@member_run_hash, /@reference_run_hash (strings),
//   /@complete = 1
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "host/output/h5file.hpp"

namespace cf::h5 {

/// Outcome of one comparison of a member with the reference (host/analysis/compare.hpp's
/// statuses). The integer is what the files store.
enum class ComparisonStatus : std::int32_t {
  Ok = 0,        ///< correlations computed
  Nodal = 1,     ///< fewer than 3 eigenfunctions with 2 nodal domains
  Eigen = 2,     ///< an eigen post-check failed
  Gate = 3,      ///< spherical map not bijective within the gate
  Constant = 4,  ///< a texture has zero variance
  Other = 5,     ///< anything else (a surface the analysis refused, a non-finite texture, ...)
};

struct ComparisonStatusInfo {
  ComparisonStatus status;
  std::string_view name;  ///< as host/analysis/compare.hpp spells it
  std::string_view description;
};
/// Every status, in code order.
inline constexpr std::array<ComparisonStatusInfo, 6> kComparisonStatuses{{
    {ComparisonStatus::Ok, "OK", "correlations computed"},
    {ComparisonStatus::Nodal, "NODAL", "fewer than 3 of u1..u6 have exactly 2 nodal domains"},
    {ComparisonStatus::Eigen, "EIGEN", "an eigen post-check failed"},
    {ComparisonStatus::Gate, "GATE", "the spherical map is not bijective within the gate"},
    {ComparisonStatus::Constant, "CONSTANT", "a texture has zero variance"},
    {ComparisonStatus::Other, "OTHER", "anything else (the message is in detail_json)"},
}};

/// "OK", "NODAL", ...
std::string_view status_name(ComparisonStatus s);
/// The status with exactly this name; Other for any other text.
ComparisonStatus status_from_name(std::string_view name);
/// The `codes` attribute of the summary's status arrays: "0=OK 1=NODAL 2=EIGEN 3=GATE 4=CONSTANT 5=OTHER".
std::string status_codes_legend();

/// Statuses as the int32 codes the files store, and back: DataError naming the file and
/// dataset `path` at a code that is no status.
std::vector<std::int32_t> status_codes(const std::vector<ComparisonStatus>& s);
std::vector<ComparisonStatus> statuses_from_codes(const File& f, const std::string& path,
                                                  const std::vector<std::int32_t>& codes);

/// One comparison's details (an object of /detail_json).
struct StudyMemberDetail {
  std::int64_t step = 0;
  std::string texture;  ///< "A1", "A2", "A1curv"
  std::string status;   ///< the full status text, e.g. "NODAL(A)" or "OTHER: <message>"
  std::array<int, 3> selection_member{0, 0, 0}, selection_reference{0, 0, 0};
  std::int64_t flipped_member = 0;  ///< flipped triangles of the member's spherical map
  double degree_member = 0;         ///< its degree (NaN is stored as JSON null)
  double smooth_time = 0;           ///< heat-smoothing time T used, length^2
  bool operator==(const StudyMemberDetail&) const = default;
};

/// Per-texture arrays, one entry per snapshot step (selection: 3 per step).
struct StudyMemberTexture {
  std::string name;
  std::vector<double> corr, corr_area, corr_rev, corr_rev_area;
  std::vector<ComparisonStatus> status;
  std::vector<std::int32_t> selection;
  std::vector<double> flipped_area_fraction, degree;
  bool operator==(const StudyMemberTexture&) const = default;
};

/// The member's surface at the last snapshot, mapped back by M_ab^-1 (figures).
struct StudyMemberSurface {
  std::vector<double> positions;  ///< nv x 3
  std::vector<double> texture;    ///< nv (empty when the comparison failed)
  std::string texture_name;
  bool operator==(const StudyMemberSurface&) const = default;
};

/// Six eigenfunctions u1..u6 of the reference surface at one snapshot (figures).
struct StudyMemberEigen {
  std::int64_t step = 0;
  std::vector<double> eigenvectors;  ///< 6 x nv, row j = u_{j+1}
  std::vector<double> positions;     ///< nv x 3
  std::array<std::int32_t, 3> selected{0, 0, 0};
  bool operator==(const StudyMemberEigen&) const = default;
};

/// What a member analysis was built from (host/study/member_identity.hpp computes the hashes).
struct StudyMemberIdentity {
  std::string analysis_hash;       ///< root attribute run_hash
  std::string member_run_hash;     ///< root attribute member_run_hash: the member result's run_hash
  std::string reference_run_hash;  ///< root attribute reference_run_hash: the reference result's
  bool operator==(const StudyMemberIdentity&) const = default;
};

/// The group `grp` ("/render/eigen/smooth" or ".../folded") of a member analysis or of the
/// summary, in this order: eigenvectors [6 x nv], positions [nv x 3], triangles int32 [nf x 3]
/// (only when `triangles` is given: the summary's), selected int32 [3], attribute step.
void write_eigen_group(File& f, const std::string& grp, const StudyMemberEigen& e,
                       const std::vector<std::int32_t>* triangles = nullptr);
/// The group back (without its triangles); DataError naming the file when selected is not 3 indices.
StudyMemberEigen read_eigen_group(const File& f, const std::string& grp);

struct StudyMemberRecord {
  double a = 1, b = 1;
  std::vector<std::int64_t> steps;
  std::vector<double> frob, frob_A, norm_b, gi;  ///< ||M(t)-M(0)||_F, ||A(t)-A(0)||_F, |b(t)-b(0)|, GI
  /// Fold wavelength (normalised length units; NaN without an estimate) and its dominant
  /// spherical-harmonic degree (0 without) per step: empty unless [analysis] wavelength.
  std::vector<double> wavelength, wavelength_degree;
  std::vector<StudyMemberTexture> textures;
  std::vector<StudyMemberDetail> detail;     ///< step-major, then texture
  std::optional<StudyMemberSurface> render;  ///< at the last snapshot step
  std::optional<StudyMemberEigen> eigen_smooth, eigen_folded;
  std::optional<StudyMemberIdentity> identity;  ///< absent when run_hash is not stored
  bool operator==(const StudyMemberRecord&) const = default;
};

/// Writes the whole layout above into a new file (not committed). std::invalid_argument when
/// the arrays' lengths disagree with `steps`.
void write_study_member(File& f, const StudyMemberRecord& r);
/// Reads a complete member analysis file (DataError naming the file and object when a part is
/// missing or has the wrong shape).
StudyMemberRecord read_study_member(const File& f);

/// The detail objects as the JSON text of /detail_json, and back.
std::string study_member_detail_json(const std::vector<StudyMemberDetail>& d);
std::vector<StudyMemberDetail> parse_study_member_detail(const std::string& json, const std::string& where);

}  // namespace cf::h5
