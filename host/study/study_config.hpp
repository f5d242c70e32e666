#pragma once
// A study's configuration: TOML (docs/configuration.md), the study's own sections [study],
// [mesh], [grid], [snapshots], [analysis], [parallel] beside the model's sections
// ([mechanics], [growth], [core], [contact], [solver]; host/sim/sim_config.hpp). Unknown keys
// are rejected; every bad value is a UsageError naming the file, line and key.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "host/analysis/compare.hpp"
#include "host/gen/generate.hpp"
#include "host/sim/sim_config.hpp"
#include "host/study/grid.hpp"

namespace cf {

/// Bounds of every grid value and of 1/(ab): each axis of M_ab = diag(a, b, 1/(ab)) is scaled by
/// at most a factor 2 either way. The study compares small perturbations of the reference (the
/// paper: 0.9..1.1); the run's time step comes from the reference mesh's spacing, and a mesh
/// squeezed far below it no longer matches the model's element layers through the cortex.
inline constexpr double kGridMin = 0.5, kGridMax = 2.0;
/// Most members a grid may have (the product of its axes).
inline constexpr int kMaxMembers = 100000;
/// Most steps a member run may take (the last snapshot / dt): beyond, the run would not end in
/// any useful time, and step counts near 2^63 overflow.
inline constexpr double kMaxSteps = 1e9;
/// Largest [analysis] smooth_steps (as `cortexfold compare --smooth-steps`).
inline constexpr long long kMaxSmoothSteps = 10000;
/// Largest [analysis] eigenpairs (as `cortexfold compare --eigenpairs`).
inline constexpr long long kMaxEigenpairs = 500;

/// [slurm]: how `cortexfold study --slurm` fits the job scripts to the cluster; each key also a
/// --slurm-<key> option of `study` (the option wins). time and mem left out: computed from the
/// run's estimate (host/study/slurm.hpp, slurm_time_for and slurm_memory_for).
struct SlurmConfig {
  std::string partition, account, qos;  ///< "" = the cluster's defaults
  std::string time, mem;                ///< "" = from the estimate
  int cpus_per_task = 2;
  std::vector<std::string> extra;       ///< more sbatch options, one #SBATCH line each
  double tet_steps_per_cpu_second = 0;  ///< rate of the time estimate; 0 = kTetStepsPerCpuSecond
};

struct StudyConfig {
  std::string name = "study";
  std::filesystem::path out_dir = "out";
  std::string source = "<embedded default>";  ///< where the config came from (messages)
  std::string toml_text;                      ///< the configuration as given
  // [mesh]
  std::string mesh_path;                  ///< relative paths are relative to the config file
  std::string mesh_path_where;            ///< "file:line: mesh.path" for messages
  std::optional<EllipsoidSpec> generate;  ///< when no path: generated once
  // [grid]: grid.a / grid.b, or [[grid.axis]] tables (docs/configuration.md)
  StudyGrid grid;
  // [snapshots]: steps, or model times t (converted with the run's dt)
  std::vector<long long> snapshot_steps;
  std::vector<double> snapshot_t;
  std::string snapshots_where;  ///< "file:line: snapshots.t" (or .steps) for messages
  // [analysis]
  analysis::CompareOptions compare;  ///< texture is set per texture below
  std::vector<analysis::TextureKind> textures{analysis::kStudyDefaultTextures.begin(),
                                              analysis::kStudyDefaultTextures.end()};
  std::string eigenpairs_where;  ///< "file:line: analysis.eigenpairs" (checked against the mesh)
  /// [analysis] wavelength: also store every member's fold wavelength per snapshot (of its A2 on
  /// its own sphere map, analysis::surface_wavelength) in the member records and the summary.
  bool wavelength = false;
  // [parallel]
  long long checkpoint_every = 0;
  double checkpoint_seconds = 120;
  /// Members simulated at the same time as child processes (host/study/local_jobs.hpp);
  /// 0 = auto: one per OpenMP thread, each on one thread, capped by the memory limit and the
  /// number of members still to run; 1 = one after the other with every thread.
  long long jobs = 0;
  // [slurm]
  SlurmConfig slurm;
  // model
  SimConfig sim;
  bool render = true;  ///< store the surfaces and eigenfunctions the figures need
};

/// The embedded default study (a brain-proportioned graded ellipsoid, 3 x 3 grid); its text.
const char* default_study_toml();

/// Parses and validates a study config (UsageError naming file, line and key).
StudyConfig parse_study_config(const std::string& toml_text, const std::string& source,
                               const std::filesystem::path& base_dir);
StudyConfig load_study_config(const std::string& path);  ///< "" = the embedded default

}  // namespace cf
