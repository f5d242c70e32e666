#pragma once
// The simulation side of a study: the reference mesh and the resolved run parameters every
// member shares, one member's simulation, and how many members run at once.
#include <vector>

#include "host/mesh/tet_mesh.hpp"
#include "host/sim/run.hpp"
#include "host/study/local_jobs.hpp"
#include "host/study/member_identity.hpp"
#include "host/study/study.hpp"

namespace cf {

/// What every member run shares, resolved once per process.
struct StudyPrepared {
  TetMesh mesh;  ///< normalised, reordered reference mesh
  Normalization norm;
  SimConfig sim;  ///< resolved (a estimated from the reference mesh when not given)
  double dt = 0;
  long long steps = 0;
  std::vector<long long> snapshot_steps;  ///< resolved, includes 0 and steps
  RunMemoryEstimate run_memory;           ///< one member run (checked here, caps --jobs)
  std::vector<MemberRun> runs;            ///< per member index: its model config, dt and steps
};

/// Creates <out>/members, removes stale temporaries, generates the reference mesh once into
/// <out>/reference.mesh when the config has no mesh.path (later runs reuse that file), loads,
/// normalises and reorders it, checks one member run's memory and resolves dt, the steps and
/// the snapshot steps. UsageError for eigenpairs the reference surface cannot have.
StudyPrepared prepare_study(const StudyConfig& cfg, bool quiet);

/// Simulates member m into <out>/members/<name>.h5 under its lock (resumed from its checkpoint,
/// skipped when complete). A DataError names the member.
void simulate_member(const StudyConfig& cfg, const StudyPrepared& p, const Member& m, const StudyOptions& opt);

/// <out>/members/<name>.h5.progress: the ProgressStatus (host/core/progress.hpp) a running
/// member's process keeps up to date; the study's parent sums them into its progress line.
std::filesystem::path member_progress_path(const std::filesystem::path& out_dir, const Member& m);

/// Simulates every member that is not complete: as child processes (resolve_jobs) or one after
/// the other in this process; under MPI only this rank's share (index % size == rank).
void simulate_all_members(const StudyConfig& cfg, const StudyPrepared& p, const std::vector<Member>& members,
                          const StudyOptions& opt);

/// How many members run at once (StudyConfig::jobs, --jobs): 1 under MPI, for --member, without
/// the executable's path, or with one thread; otherwise the request, or auto = one per thread
/// capped by the memory limit (each child is one member run: host/sim/run.hpp's estimate).
void resolve_jobs(const StudyConfig& cfg, const StudyOptions& opt, const StudyPrepared& p, int pending,
                  MemberProcessSpec& spec);

}  // namespace cf
