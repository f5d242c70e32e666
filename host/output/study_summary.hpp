#pragma once
// The study summary <out>/summary.h5 (docs/hdf5-schema.md, "study summary"): every member's
// analysis (host/output/study_member.hpp) gathered on the (step, a, b) grid, plus the figure
// data of scripts/plot_study.py.
//
// Layout (grids float64 [ns, na, nb] row-major for the (a, b) study; for any other grid
// [ns, n1, n2, ...] over its axes (product) or [ns, members] (zip); NaN where a member is
// missing):
//   provenance attributes and /config/{toml,json} (host/output/schema.hpp); /@study (string),
//   /@dt (float64), /@reference_member (int64: the member index of a = b = 1)
//   /grid/a float64 [na], /grid/b float64 [nb] (the (a, b) study only), /steps int64 [ns],
//   /t float64 [ns] (= step * dt; the reference member's)
//   /grid/axes             group, @keys (JSON list of the axis keys in axis order), @combine
//                          ("product" | "zip"), @members (JSON list of the member names in index
//                          order); /grid/axes/<i> float64 [n_i], @key
//   /grid/member_dt float64 [members], /grid/member_steps int64 [members, ns]: each member's
//                          time step and snapshot steps (they differ from the reference's when an
//                          axis changes dt and the snapshots are given as t)
//   /frob, /frob_A, /norm_b, /gi
//   /wavelength, /wavelength_degree   only with [analysis] wavelength (host/output/study_member.hpp)
//   per texture T: /corr/T/{plain,area}, /corr_reverse/T/{plain,area},
//                  /map/T/{flipped_area_fraction,degree}, /status/T int32 [ns, na, nb]
//                  (@codes "0=OK 1=NODAL ..."), /selection/T int32 [ns, na, nb, 3]
//   /members_json          string: {member name: that member's detail_json array}
//   /render/members        group, @step (int64: the last snapshot), @texture (string, when a
//                          member is rendered); per rendered member /render/members/<name>/
//                          {positions [nv,3], texture [nv], triangles int32 [nf,3]}, @a, @b
//   /render/eigen/{smooth,folded}/{eigenvectors [6,nv], positions [nv,3], triangles int32 [nf,3],
//                          selected int32 [3]}, @step
//   /@member_run_hashes, /@member_analysis_hashes  strings, JSON objects {member name: run_hash}
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "host/output/h5file.hpp"
#include "host/output/study_member.hpp"

namespace cf::h5 {

/// One texture's grids, each [ns, na, nb] (selection [ns, na, nb, 3]).
struct StudySummaryTexture {
  std::string name;
  std::vector<double> corr_plain, corr_area, corr_reverse_plain, corr_reverse_area;
  std::vector<double> flipped_area_fraction, degree;
  std::vector<ComparisonStatus> status;
  std::vector<std::int32_t> selection;
  bool operator==(const StudySummaryTexture&) const = default;
};

struct StudySummaryMemberSurface {
  std::string name;  ///< the member's name, e.g. "a0.9000_b1.1000"
  double a = 1, b = 1;
  std::vector<double> positions, texture;  ///< nv x 3, nv
  bool operator==(const StudySummaryMemberSurface&) const = default;
};

/// One axis of the grid (/grid/axes/<i>).
struct StudySummaryAxis {
  std::string key;  ///< "a", "b" or a model key "section.key"
  std::vector<double> values;
  bool operator==(const StudySummaryAxis&) const = default;
};

struct StudySummaryRecord {
  // provenance (written by host/output/schema.hpp; read back: command_line and omp_threads)
  std::string command_line;
  int omp_threads = 1;
  std::string config_toml, config_json;
  std::string study;  ///< [study] name
  double dt = 0;
  std::int64_t reference_member = 0;
  std::vector<double> grid_a, grid_b;  ///< the (a, b) study's axes (empty for any other grid)
  /// Every axis in order; empty: the grid is grid_a x grid_b and /grid/axes is not written.
  std::vector<StudySummaryAxis> axes;
  std::string combine = "product";         ///< "product" or "zip"
  std::vector<std::string> member_names;   ///< index order (@members of /grid/axes)
  std::vector<double> member_dt;           ///< [members] (written with the axes)
  std::vector<std::int64_t> member_steps;  ///< [members, ns]
  std::vector<std::int64_t> steps;
  std::vector<double> t;
  std::vector<double> frob, frob_A, norm_b, gi;       ///< [ns, grid shape...] (grid_shape)
  std::vector<double> wavelength, wavelength_degree;  ///< [ns, grid shape...], or both empty
  std::vector<StudySummaryTexture> textures;          ///< in the configuration's order
  /// Each member's details (written as one JSON object keyed by name; read back in name order).
  std::vector<std::pair<std::string, std::vector<StudyMemberDetail>>> members;
  // figure data
  std::int64_t render_step = 0;
  std::string render_texture;                             ///< "" when no member surface is rendered
  std::vector<std::int32_t> triangles;                    ///< nf x 3, the reference surface's (shared by every surface)
  std::vector<StudySummaryMemberSurface> render_members;  ///< read back in name order
  std::optional<StudyMemberEigen> eigen_smooth, eigen_folded;
  /// Member name -> run_hash of the member result / member analysis the summary was built from
  /// (root attributes member_run_hashes, member_analysis_hashes; empty when not stored).
  std::vector<std::pair<std::string, std::string>> member_run_hashes, member_analysis_hashes;
  bool operator==(const StudySummaryRecord&) const = default;
};

/// The dimensions of the per-member arrays: {ns, na, nb} without axes, else {ns, n1, n2, ...}
/// (product) or {ns, members} (zip).
std::vector<hsize_t> summary_grid_dims(const StudySummaryRecord& r);

/// Writes the layout above into a new file (not committed). std::invalid_argument when a grid's
/// size is not the product of summary_grid_dims.
void write_study_summary(File& f, const StudySummaryRecord& r);
/// Reads a complete summary (DataError naming the file and object when a part is missing or has
/// the wrong shape).
StudySummaryRecord read_study_summary(const File& f);

}  // namespace cf::h5
