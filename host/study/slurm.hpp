#pragma once
// Slurm job scripts for a study: a job array with one task per member (`cortexfold study
// CONFIG --member $SLURM_ARRAY_TASK_ID`) and a merge job that depends on it
// (`cortexfold study CONFIG --merge`), plus submit.sh that submits both with the dependency.
#include <filesystem>
#include <string>

namespace cf {

struct SlurmOptions {
  std::filesystem::path binary;   ///< absolute path of the cortexfold executable
  std::filesystem::path config;   ///< absolute path of the study config ("" = embedded default)
  std::filesystem::path out_dir;  ///< study output folder (absolute)
  int members = 0;                ///< array size
  int cpus_per_task = 2;
  int max_parallel = 0;   ///< "%N" throttle of the array (0: none)
  std::string partition;  ///< "" = cluster default
  std::string time_limit = "24:00:00";
  std::string mem_per_task;  ///< e.g. "4G"; "" = cluster default
  std::string job_name = "cortexfold";
};

struct SlurmScripts {
  std::filesystem::path array_script, merge_script, submit_script;
};

/// Writes <out_dir>/slurm/{members.sbatch, merge.sbatch, submit.sh} (atomically) and returns
/// their paths. Logs go to <out_dir>/slurm/logs/.
SlurmScripts write_slurm_scripts(const SlurmOptions& opt);

}  // namespace cf
