#pragma once
// The files of a study's members under <out>/members/ (docs/hdf5-schema.md, "study member
// analysis"; the member results are simulation results, host/sim/run.hpp):
//   <name>.h5            the member's simulation result (atomic; resumed from <name>.h5.ckpt.h5)
//   <name>.h5.lock       held (flock) by the process running that member
//   <name>.analysis.h5   its comparison with the reference (host/output/study_member.hpp)
//   *.tmp-<pid>          temporaries of atomic writes (host/core/atomic_file.hpp); a killed
//                        writer's are removed by the next run
#include <filesystem>
#include <string>

#include "host/study/grid.hpp"

namespace cf {

std::filesystem::path member_result_path(const std::filesystem::path& out_dir, const Member& m);
std::filesystem::path member_analysis_path(const std::filesystem::path& out_dir, const Member& m);

/// create_directories, with the failure (a path under a file, a read-only or full disk) as an
/// IoError naming the folder.
void make_output_dirs(const std::filesystem::path& dir);

/// Removes the "<name>.tmp-<pid>" files in `dir` whose writing process no longer exists, so
/// reruns after a kill do not pile them up (they are never read as results).
void remove_stale_temporaries(const std::filesystem::path& dir);

/// An exclusive lock on <member>.h5.lock for as long as this process runs the member: a rerun
/// started while a killed study's member processes are still writing their final checkpoints
/// (or two Slurm tasks given the same index) waits instead of running the member twice. flock
/// locks are released by the kernel when the holder dies, so a crash never leaves one behind.
class MemberLock {
 public:
  MemberLock(const std::filesystem::path& path, const std::string& label, bool quiet);
  ~MemberLock();
  MemberLock(const MemberLock&) = delete;
  MemberLock& operator=(const MemberLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace cf
