// `cortexfold study [CONFIG] [--out DIR] [--jobs J] [--member K | --merge | --slurm] [--memory-limit SIZE|off]
//  [--quiet] [--no-figures]`
// The perturbation study (host/study/study.hpp). With no CONFIG: the embedded default.
#include <fmt/format.h>
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#ifdef CORTEXFOLD_HAVE_MPI
#include <mpi.h>
#endif

#include "host/cli/commands.hpp"
#include "host/core/error.hpp"
#include "host/core/log.hpp"
#include "host/core/output_path.hpp"
#include "host/sim/run.hpp"
#include "host/study/slurm.hpp"
#include "host/study/study.hpp"

namespace cf::cli {
namespace {

struct StudyArgs {
  std::string config, out, memory_limit;
  int member = -1, jobs = -1;
  bool merge = false, slurm = false, quiet = false, no_figures = false, print_default = false;
  // --slurm-*: override [slurm] (host/study/study_config.hpp)
  std::string slurm_partition, slurm_account, slurm_qos, slurm_time, slurm_mem;
  int slurm_cpus = 0;
  std::vector<std::string> slurm_extra;
};

std::string self_path() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "cortexfold";
  buf[n] = 0;
  return buf;
}

void run(const StudyArgs& a) {
  if (a.print_default) {
    fmt::print("{}", default_study_toml());
    return;
  }
  if ((a.member >= 0) + a.merge + a.slurm > 1) throw UsageError("--member, --merge and --slurm exclude each other");
  if (!a.memory_limit.empty()) {
    // Validated here; handed to every member run (and to member processes this one starts)
    // as the environment variable run_simulation reads when no option is given.
    parse_memory_limit(a.memory_limit, "--memory-limit");
    ::setenv("CORTEXFOLD_MEMORY_LIMIT", a.memory_limit.c_str(), 1);
  }
  if (a.jobs >= 0) check_threads_option(a.jobs, "--jobs", "one per thread");
  StudyConfig cfg = load_study_config(a.config);
  if (!a.out.empty()) cfg.out_dir = a.out;
  if (!a.slurm_partition.empty()) cfg.slurm.partition = a.slurm_partition;
  if (!a.slurm_account.empty()) cfg.slurm.account = a.slurm_account;
  if (!a.slurm_qos.empty()) cfg.slurm.qos = a.slurm_qos;
  if (!a.slurm_time.empty()) check_slurm_time(cfg.slurm.time = a.slurm_time, "--slurm-time");
  if (!a.slurm_mem.empty()) check_slurm_memory(cfg.slurm.mem = a.slurm_mem, "--slurm-mem");
  if (a.slurm_cpus > 0) cfg.slurm.cpus_per_task = a.slurm_cpus;
  for (const std::string& e : a.slurm_extra) check_slurm_extra(e, "--slurm-extra");
  cfg.slurm.extra.insert(cfg.slurm.extra.end(), a.slurm_extra.begin(), a.slurm_extra.end());
  // The output folder refused up front (a file, a device, an input, not writable), before any
  // member runs.
  std::vector<CommandPath> inputs;
  if (!a.config.empty()) inputs.push_back({a.config, "config", ""});
  if (!cfg.mesh_path.empty()) inputs.push_back({cfg.mesh_path, "mesh.path", ""});
  check_output_folder({cfg.out_dir, a.out.empty() ? "[study] out" : "--out", ""}, inputs);
  StudyOptions o;
  o.member = a.member;
  o.jobs = a.jobs;
  o.merge = a.merge;
  o.slurm = a.slurm;
  o.quiet = a.quiet;
  o.figures = !a.no_figures;
  o.binary = self_path();
  o.config_path = a.config.empty() ? "" : std::filesystem::absolute(a.config).string();
#ifdef CORTEXFOLD_HAVE_MPI
  // Only under a launcher (mpirun/srun set these): a plain run stays an ordinary process.
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (launched && o.member < 0 && !o.slurm && !o.merge) {
    MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &o.mpi_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &o.mpi_size);
    if (o.mpi_rank != 0) o.quiet = true;
    o.barrier = [] { MPI_Barrier(MPI_COMM_WORLD); };
    try {
      run_study(cfg, o);  // every rank its share of members; rank 0 merges after the barrier
    } catch (const Error& e) {
      std::fprintf(stderr, "cortexfold: error (MPI rank %d): %s\n", o.mpi_rank, e.what());
      MPI_Abort(MPI_COMM_WORLD, e.exit_code());  // the other ranks would wait at the barrier
    }
    MPI_Finalize();
    return;
  }
#endif
  run_study(cfg, o);
}

}  // namespace

void register_study(CLI::App& app) {
  auto a = std::make_shared<StudyArgs>();
  auto* sub = app.add_subcommand(
      "study", "the perturbation study: simulate every (a, b) member, compare with the reference, summary + figures");
  sub->add_option("config", a->config, "study TOML (default: the embedded default study; see --print-default)");
  auto* out = sub->add_option("-o,--out", a->out, "output folder (overrides [study] out)");
  sub->add_option("--member", a->member, "run only member K's simulation (a Slurm array task)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--jobs", a->jobs,
                  "members simulated at once, as processes ([parallel] jobs; 0: one per thread, each on one thread, "
                  "capped by memory; 1: one after the other with every thread)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--merge", a->merge, "only analyse the completed members and write the summary and figures");
  sub->add_flag("--slurm", a->slurm, "write a Slurm job array + dependent merge job into <out>/slurm/");
  sub->add_option("--slurm-partition", a->slurm_partition, "--slurm: partition (overrides [slurm] partition)");
  sub->add_option("--slurm-account", a->slurm_account, "--slurm: account ([slurm] account)");
  sub->add_option("--slurm-qos", a->slurm_qos, "--slurm: QoS ([slurm] qos)");
  sub->add_option("--slurm-time", a->slurm_time,
                  "--slurm: time limit per task, e.g. 02:00:00 ([slurm] time; default: from the tet-steps)");
  sub->add_option("--slurm-mem", a->slurm_mem,
                  "--slurm: memory per task, e.g. 4G ([slurm] mem; default: the run estimate + margin)");
  sub->add_option("--slurm-cpus-per-task", a->slurm_cpus, "--slurm: CPUs per task ([slurm] cpus_per_task, 2)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--slurm-extra", a->slurm_extra,
                  "--slurm: one more sbatch option per use, e.g. --slurm-extra=--constraint=avx2 ([slurm] extra)");
  sub->add_option("--memory-limit", a->memory_limit,
                  "memory one member's run may use (512M, 8G, ...; off: no check); default $CORTEXFOLD_MEMORY_LIMIT, "
                  "else the available memory. The study is refused up front when a run's estimate exceeds it");
  sub->add_flag("--no-figures", a->no_figures, "skip the figures (make them later with `cortexfold plot OUT`)");
  sub->add_flag("--print-default", a->print_default, "print the embedded default study config and exit");
  sub->callback([a, out] {
    a->quiet = !log::show_info();  // -q/--quiet, CORTEXFOLD_LOG_LEVEL (host/core/log.hpp)
    if (out->count() > 0 && a->out.empty()) throw UsageError("--out: must not be empty (the study's output folder)");
    run(*a);
  });
}

}  // namespace cf::cli
