#include "host/study/study.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/progress.hpp"
#include "host/output/study_summary.hpp"
#include "host/study/figures.hpp"
#include "host/study/member_files.hpp"
#include "host/study/member_identity.hpp"
#include "host/study/simulate_members.hpp"
#include "host/study/slurm.hpp"
#include "host/study/study_analysis.hpp"

namespace cf {
namespace fs = std::filesystem;

fs::path run_study(const StudyConfig& cfg, const StudyOptions& opt) {
  const std::vector<Member> members = cfg.grid.members();
  const Member ref = members[static_cast<size_t>(cfg.grid.reference_index())];
  // Before anything is created: a config naming a missing mesh is a usage error (every mode
  // needs the mesh). Not in parse_study_config, so configs can be read where the mesh is not.
  if (!cfg.mesh_path.empty() && !fs::is_regular_file(cfg.mesh_path))
    throw UsageError((cfg.mesh_path_where.empty() ? cfg.source + ": mesh.path" : cfg.mesh_path_where) +
                     ": no mesh file at " + cfg.mesh_path +
                     " (relative paths are relative to the config file's folder)");
  make_output_dirs(cfg.out_dir);
  check_writable(cfg.out_dir / "summary.h5");
  if (opt.slurm) {
    // The reference mesh is generated here, once, so the array tasks do not all generate it.
    const StudyPrepared p = prepare_study(cfg, opt.quiet);
    SlurmOptions so;
    const SlurmConfig& sc = cfg.slurm;
    so.partition = sc.partition;
    so.account = sc.account;
    so.qos = sc.qos;
    so.cpus_per_task = sc.cpus_per_task;
    so.extra = sc.extra;
    const double rate = sc.tet_steps_per_cpu_second > 0 ? sc.tet_steps_per_cpu_second : kTetStepsPerCpuSecond;
    long long steps = p.steps;  // the longest member (an axis may change dt)
    for (const MemberRun& r : p.runs) steps = std::max(steps, r.steps);
    const double tet_steps = static_cast<double>(steps) * static_cast<double>(p.mesh.num_tets());
    so.time_limit = sc.time.empty() ? slurm_time_for(tet_steps, rate, sc.cpus_per_task) : sc.time;
    so.mem_per_task = sc.mem.empty() ? slurm_memory_for(static_cast<double>(p.run_memory.total())) : sc.mem;
    if (!opt.quiet)
      spdlog::info(
          "study: Slurm tasks of {} CPUs, --time={} ({}: {:.3g} tet-steps at {:.3g} per CPU-second), --mem={} ({})",
          so.cpus_per_task, so.time_limit, sc.time.empty() ? "estimated" : "given", tet_steps, rate, so.mem_per_task,
          sc.mem.empty() ? "run estimate x 1.25 + 512 MiB" : "given");
    so.binary = opt.binary;
    so.config = opt.config_path.empty() ? fs::path() : fs::absolute(opt.config_path);
    so.out_dir = fs::absolute(cfg.out_dir);
    so.members = static_cast<int>(members.size());
    so.job_name = "cortexfold-" + cfg.name;
    auto s = write_slurm_scripts(so);
    fmt::print("wrote {}, {} and {}; submit with: bash {}\n", s.array_script.string(), s.merge_script.string(),
               s.submit_script.string(), s.submit_script.string());
    return {};
  }
  StudyPrepared p = prepare_study(cfg, opt.quiet);
  if (opt.member >= 0) {
    if (opt.member >= static_cast<int>(members.size()))
      throw UsageError(fmt::format("--member {}: the study has members 0..{}", opt.member, members.size() - 1));
    simulate_member(cfg, p, members[static_cast<size_t>(opt.member)], opt);
    return {};
  }
  if (!opt.merge) {
    simulate_all_members(cfg, p, members, opt);
    if (opt.barrier) opt.barrier();
    if (opt.mpi_rank != 0) return {};
  }
  for (const Member& m : members) {
    if (!member_matches(member_result_path(cfg.out_dir, m), member_run_hash(p, m)))
      throw DataError("incomplete-study",
                      fmt::format("{}: member {} ({}) has no complete result; run its simulation "
                                  "(cortexfold study CONFIG --member {}) before --merge",
                                  member_result_path(cfg.out_dir, m).string(), m.index, m.name(), m.index));
  }
  Progress prog("analysis", static_cast<long long>(members.size()), "members", opt.quiet, 0.0);
  long long done = 0;
  for (const Member& m : members) {
    analyse_member_cached(cfg, p, m, ref);
    prog.update(++done, m.name());
  }
  prog.finish();
  const h5::StudySummaryRecord rec = gather_summary(cfg, p, members, ref);
  const fs::path summary = write_summary(cfg.out_dir / "summary.h5", rec);
  if (!opt.quiet) spdlog::info("study: wrote {}", summary.string());
  report_failed_comparisons(rec, summary);
  if (opt.figures) make_figures(summary, cfg.out_dir / "figures", opt.quiet);
  return summary;
}

}  // namespace cf
