#pragma once
// Which member files on a study's folder belong to the study as configured now. A member result
// carries the run hash of its simulation (host/sim/run_identity.hpp); a member analysis carries
// an analysis hash made of its member's and the reference's run hashes, the study's [analysis]
// section and its render roles. A file whose hash differs (the config was edited, the file was
// copied from another grid point or another study) is not reused: the member is recomputed.
// The summary records the hashes it was built from (h5::StudySummaryRecord::member_run_hashes,
// member_analysis_hashes). The files store them through host/output (study_member.hpp,
// study_summary.hpp, schema.hpp's run identity).
#include <filesystem>
#include <string>
#include <vector>

#include "host/mesh/normalize.hpp"
#include "host/mesh/tet_mesh.hpp"
#include "host/output/study_summary.hpp"
#include "host/sim/run_identity.hpp"
#include "host/sim/simulation.hpp"
#include "host/study/grid.hpp"
#include "host/study/study_config.hpp"

namespace cf {

/// True when `file` is a complete cortexfold HDF5 file whose run hash (h5::read_run_hash) equals
/// `expected_hash`. False when it is missing, incomplete, unreadable or of another run; then
/// *why (when given) says which: empty when the file does not exist, else the reason (naming the
/// differing identity keys when the file records them and `expected` is given).
bool member_matches(const std::filesystem::path& file, const std::string& expected_hash, std::string* why = nullptr,
                    const RunIdentity* expected = nullptr);

/// What one member simulates: the study's resolved model config with the member's model keys
/// applied (host/sim/sim_config.hpp, as `--set key=value`), its time step and steps. Members
/// without model keys (the (a, b) study) share the study's. A member whose keys change dt
/// (mechanics.K, rho, a, dt_factor, dt) takes the snapshots given as t at its own steps (the
/// same model times); given as steps, at the same steps.
struct MemberRun {
  SimConfig sim;
  double dt = 0;
  long long steps = 0;
  std::vector<long long> snapshot_steps;  ///< resolved, includes 0 and steps
};

/// The snapshot steps [snapshots] asks for at time step dt: its `steps`, then each `t` rounded
/// to the nearest step (unsorted, not yet resolved). UsageError, naming `who` ("" for the whole
/// study, else e.g. "member 3 (H0=0.03): "), when a snapshot lies more than kMaxSteps away.
std::vector<long long> requested_snapshot_steps(const StudyConfig& cfg, double dt, const std::string& who);

/// Every member's run (index = member index) from the study's resolved model (sim, dt, steps,
/// snapshot_steps). UsageError naming the member when its snapshots would never finish or two
/// snapshot times fall on one of its steps.
std::vector<MemberRun> plan_member_runs(const StudyConfig& cfg, const std::vector<Member>& members,
                                        const SimConfig& sim, double dt, long long steps,
                                        const std::vector<long long>& snapshot_steps);

/// The identity of member m of a study prepared as (mesh, norm) with the run `r`: run_identity
/// of the RunSpec the study's run_member builds (snapshot_nodes off).
RunIdentity member_run_identity(const TetMesh& mesh, const Normalization& norm, const MemberRun& r, const Member& m);
/// For the study's Prepared (fields mesh, norm, runs: one MemberRun per member index).
template <class Prepared>
RunIdentity member_run_identity(const Prepared& p, const Member& m) {
  return member_run_identity(p.mesh, p.norm, p.runs.at(static_cast<size_t>(m.index)), m);
}
template <class Prepared>
std::string member_run_hash(const Prepared& p, const Member& m) {
  return member_run_identity(p, m).hash();
}

/// The hash a member analysis must carry: its inputs' run hashes, the [analysis] table of the
/// study's TOML text (canonical form) and whether it holds the renders.
std::string member_analysis_hash(const std::string& member_hash, const std::string& reference_hash,
                                 const std::string& study_toml, bool member_render, bool reference_render);
/// The summary's member_run_hashes and member_analysis_hashes: the run_hash of each member's
/// result and analysis file ("" for a file without one), read from those files.
void record_member_hashes(h5::StudySummaryRecord& summary, const std::vector<Member>& members,
                          const std::vector<std::filesystem::path>& results,
                          const std::vector<std::filesystem::path>& analyses);
template <class ResultPath, class AnalysisPath>
void record_member_hashes(h5::StudySummaryRecord& summary, const std::vector<Member>& members, ResultPath result_of,
                          AnalysisPath analysis_of) {
  std::vector<std::filesystem::path> r, a;
  for (const Member& m : members) {
    r.push_back(result_of(m));
    a.push_back(analysis_of(m));
  }
  record_member_hashes(summary, members, r, a);
}

}  // namespace cf
