#pragma once
// Slurm job scripts for a study: a job array with one task per member (`cortexfold study
// CONFIG --member $SLURM_ARRAY_TASK_ID`) and a merge job that depends on it
// (`cortexfold study CONFIG --merge`), plus submit.sh that submits both with the dependency.
#include <filesystem>
#include <string>
#include <vector>

namespace cf {

struct SlurmOptions {
  std::filesystem::path binary;   ///< absolute path of the cortexfold executable
  std::filesystem::path config;   ///< absolute path of the study config ("" = embedded default)
  std::filesystem::path out_dir;  ///< study output folder (absolute)
  int members = 0;                ///< array size
  int cpus_per_task = 2;
  int max_parallel = 0;   ///< "%N" throttle of the array (0: none)
  std::string partition;  ///< "" = cluster default
  std::string account;    ///< "" = the user's default account
  std::string qos;        ///< "" = the association's default QoS
  std::string time_limit = "24:00:00";
  std::string mem_per_task;        ///< e.g. "4G"; "" = cluster default
  std::vector<std::string> extra;  ///< more sbatch options, one "#SBATCH" line each ("--constraint=avx2")
  std::string job_name = "cortexfold";
};

/// Memory of one member task from the run's estimate (host/sim/run.hpp, estimate_run_memory):
/// x 1.25 plus 512 MiB for what the estimate leaves out (the executable and its libraries,
/// OpenMP stacks, HDF5's caches, the spectral analysis of --merge), rounded up to whole MiB: "1234M".
std::string slurm_memory_for(double run_estimate_bytes);
/// Time limit of one member task: its tet-steps at `tet_steps_per_cpu_second` on `cpus` CPUs,
/// doubled (imperfect thread scaling, a shared node) plus 10 min (mesh load, checkpoints, the
/// result), rounded up to whole 15 min: "[D-]HH:MM:SS".
std::string slurm_time_for(double tet_steps, double tet_steps_per_cpu_second, int cpus);
/// UsageError naming `where` unless `t` is a Slurm time: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS.
void check_slurm_time(const std::string& t, const std::string& where);
/// UsageError naming `where` unless `m` is a Slurm size: a whole number with an optional K, M, G or T.
void check_slurm_memory(const std::string& m, const std::string& where);
/// UsageError naming `where` unless `line` is one sbatch option ("--x" or "--x=y", no newline).
void check_slurm_extra(const std::string& line, const std::string& where);

struct SlurmScripts {
  std::filesystem::path array_script, merge_script, submit_script;
};

/// Writes <out_dir>/slurm/{members.sbatch, merge.sbatch, submit.sh} (atomically) and returns
/// their paths. Logs go to <out_dir>/slurm/logs/.
SlurmScripts write_slurm_scripts(const SlurmOptions& opt);

}  // namespace cf
