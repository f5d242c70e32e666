#pragma once
// The perturbation study of the seed paper (section II.C, III), end to end:
//   1. the reference mesh (a file, or generated once into <out>/reference.mesh), normalised and
//      reordered;
//   2. one simulation per grid member (a, b): M_ab applied to the normalised mesh, snapshots at
//      the chosen steps, <out>/members/<name>.h5 written atomically (host/sim/run.hpp), resumed
//      from <out>/members/<name>.h5.ckpt.h5 when interrupted, skipped when complete;
//   3. per member and snapshot step: the surface mapped back by M_ab^-1, the affine fit against
//      the reference member (1, 1) and ||M(t) - M(0)||_F, and for the textures A1 and A2 the
//      spectral comparison with the reference (host/analysis/compare.hpp); cached in
//      <out>/members/<name>.analysis.h5 (atomic; recomputed only when missing);
//   4. the summary <out>/summary.h5 (docs/hdf5-schema.md, "study summary") and the figures in
//      <out>/figures/ (scripts/plot_study.py under /usr/bin/python3).
// Configuration: TOML (docs/configuration.md): the study's own sections [study], [mesh],
// [grid], [snapshots], [analysis], [parallel] beside the model's sections ([mechanics],
// [growth], [core], [contact], [solver]; host/sim/sim_config.hpp). Unknown keys are rejected.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "host/analysis/compare.hpp"
#include "host/gen/generate.hpp"
#include "host/sim/sim_config.hpp"
#include "host/study/grid.hpp"

namespace cf {

struct StudyConfig {
  std::string name = "study";
  std::filesystem::path out_dir = "out";
  std::string source = "<embedded default>";  ///< where the config came from (messages)
  std::string toml_text;                      ///< the configuration as given
  // [mesh]
  std::string mesh_path;                  ///< relative paths are relative to the config file
  std::string mesh_path_where;            ///< "file:line: mesh.path" for messages (added: config hardening)
  std::optional<EllipsoidSpec> generate;  ///< when no path: generated once
  // [grid]
  StudyGrid grid;
  // [snapshots]: steps, or model times t (converted with the run's dt)
  std::vector<long long> snapshot_steps;
  std::vector<double> snapshot_t;
  // [analysis]
  analysis::CompareOptions compare;  ///< texture is set per texture below
  std::vector<analysis::TextureKind> textures{analysis::TextureKind::A1, analysis::TextureKind::A2};
  // [parallel]
  long long checkpoint_every = 0;
  double checkpoint_seconds = 120;
  /// Members simulated at the same time as child processes (host/study/local_jobs.hpp);
  /// 0 = auto: one per OpenMP thread, each on one thread, capped by the memory limit and the
  /// number of members still to run; 1 = one after the other with every thread.
  long long jobs = 0;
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

struct StudyOptions {
  int member = -1;     ///< >= 0: run only this member's simulation (a Slurm array task)
  bool merge = false;  ///< only analyse the member files and write the summary
  bool slurm = false;  ///< only write the Slurm scripts
  bool quiet = false;
  bool figures = true;
  int jobs = -1;                   ///< >= 0 overrides [parallel] jobs (needs `binary`; MPI ranks ignore it)
  int mpi_rank = 0, mpi_size = 1;  ///< members are shared round-robin among ranks
  std::function<void()> barrier;   ///< called after the simulations (MPI: every rank waits)
  std::string binary;              ///< absolute path of this executable (Slurm scripts)
  std::string config_path;
};

/// Runs the study as the options say. Returns the summary path (empty for --member/--slurm).
std::filesystem::path run_study(const StudyConfig& cfg, const StudyOptions& opt);

}  // namespace cf
