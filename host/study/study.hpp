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
// Where each part lives: the configuration in study_config.hpp; the member files, locks and
// temporaries in member_files.hpp; steps 1-2 in simulate_members.hpp; step 3 and the summary
// in study_analysis.hpp (their file layouts: host/output/study_member.hpp, study_summary.hpp);
// the figure script in figures.hpp; run_study below only sequences them.
#include <filesystem>
#include <functional>
#include <string>

#include "host/study/study_config.hpp"

namespace cf {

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
