#pragma once
// Study members as concurrent child processes on one machine (`cortexfold study --jobs J`).
//
// Why processes and not threads: the members are independent runs; HDF5 (Debian's serial
// build) and ARPACK are not re-entrant, and a process per member keeps the member-file
// protocol of Slurm array tasks and MPI ranks (each writes its own file atomically, resumes from
// its own checkpoint). Measured on the 2-core machine of docs/configuration.md: two members as
// 2 processes x 1 thread took 49.6 s, one after the other with 2 threads 54.2 s (embedded
// default mesh, t = 0.15, summaries bitwise identical).
#include <functional>
#include <string>
#include <vector>

namespace cf {

struct MemberProcessSpec {
  std::string binary;                  ///< this executable (/proc/self/exe)
  std::vector<std::string> base_args;  ///< e.g. {"study", CONFIG, "--out", DIR, "--no-figures"}
  std::vector<int> members;            ///< member indices to run (each gets "--member K")
  std::vector<std::string> names;      ///< their names, for messages (same length)
  int jobs = 2;                        ///< processes at a time (>= 1)
  int threads_per_job = 1;             ///< OMP_NUM_THREADS of each child
  bool quiet = false;
  /// CORTEXFOLD_LOG_LEVEL of the children (host/core/log.hpp): "warning" keeps their warnings
  /// and errors and drops their info and progress lines (the parent draws the study's progress
  /// from their status files); "error" under -q.
  std::string child_log_level = "warning";
};

/// Runs every member as `binary base_args... --member K` with at most `jobs` children alive.
/// Children are in their own process group, die with SIGTERM if this process dies (they then
/// write a checkpoint, so a rerun resumes them), and receive this process's SIGINT/SIGTERM
/// once, forwarded. Returns when all children have exited. Throws Interrupted after a stop
/// signal (children checkpointed), DataError "member-failed" naming the first failed member and
/// its exit status (the others are let finish), IoError when a child cannot be started.
/// `on_done(k)` is called after member k finished successfully (progress); `on_tick(members)`,
/// when set, about every 0.2 s while children run, with the members running then.
void run_member_processes(const MemberProcessSpec& spec, const std::function<void(int)>& on_done,
                          const std::function<void(const std::vector<int>&)>& on_tick = {});

}  // namespace cf
