#include "host/study/study.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <map>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/progress.hpp"
#include "host/output/h5file.hpp"
#include "host/output/study_summary.hpp"
#include "host/study/figures.hpp"
#include "host/study/member_files.hpp"
#include "host/study/simulate_members.hpp"
#include "host/study/slurm.hpp"
#include "host/study/study_analysis.hpp"

namespace cf {
namespace fs = std::filesystem;

namespace {

// Comparisons without correlations are statuses of the summary, not errors; but a study where
// not one comparison gave a correlation (not even the reference with itself) has no result,
// and a partial failure is said, not left to be found in /status.
void report_failed_comparisons(const fs::path& summary) {
  const h5::StudySummaryRecord s = h5::read_study_summary(h5::File::open_read(summary));
  std::map<std::string, long long> by_status;
  long long total = 0, failed = 0;
  std::string first;
  for (const auto& t : s.textures)
    for (h5::ComparisonStatus st : t.status) {
      ++total;
      if (st == h5::ComparisonStatus::Ok) continue;
      ++failed;
      ++by_status[std::string(h5::status_name(st))];
    }
  if (failed == 0) return;
  for (const auto& [name, detail] : s.members)
    for (const auto& d : detail)
      if (first.empty() && d.status != "OK")
        first = name + " step " + std::to_string(d.step) + " " + d.texture + ": " + d.status;
  std::string counts;
  for (const auto& [name, n] : by_status) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, name);
  const std::string msg = fmt::format("{}: {} of {} comparisons gave no correlation ({}); the first: {}",
                                      summary.string(), failed, total, counts, first);
  if (failed == total)
    throw DataError("study-failed", msg + "; check [analysis] (eigenpairs, smooth_time) and the mesh");
  spdlog::warn("{} (see /status and /members_json)", msg);
}

}  // namespace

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
    prepare_study(cfg, opt.quiet);
    SlurmOptions so;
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
    Progress prog("study", static_cast<long long>(members.size()), "members", opt.quiet, 0.0);
    long long done = 0;
    MemberProcessSpec jobs;
    std::vector<const Member*> pending;
    for (const Member& m : members)
      if (!is_complete(member_result_path(cfg.out_dir, m))) pending.push_back(&m);
    resolve_jobs(cfg, opt, p, static_cast<int>(pending.size()), jobs);
    if (jobs.jobs > 1) {
      done = static_cast<long long>(members.size() - pending.size());
      prog.update(done, "");
      if (!opt.quiet)
        spdlog::info("study: {} members to run, {} at a time as processes of {} thread(s) each", pending.size(),
                     jobs.jobs, jobs.threads_per_job);
      for (const Member* m : pending) {
        jobs.members.push_back(m->index);
        jobs.names.push_back(m->name());
      }
      run_member_processes(jobs, [&](int k) { prog.update(++done, members[static_cast<size_t>(k)].name()); });
    } else {
      for (const Member& m : members) {
        if (m.index % opt.mpi_size == opt.mpi_rank) simulate_member(cfg, p, m, opt);
        prog.update(++done, m.name());
      }
    }
    prog.finish();
    if (opt.barrier) opt.barrier();
    if (opt.mpi_rank != 0) return {};
  }
  for (const Member& m : members) {
    if (!is_complete(member_result_path(cfg.out_dir, m)))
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
  const fs::path summary = write_summary(cfg, p, members, ref);
  if (!opt.quiet) spdlog::info("study: wrote {}", summary.string());
  report_failed_comparisons(summary);
  if (opt.figures) make_figures(summary, cfg.out_dir / "figures", opt.quiet);
  return summary;
}

}  // namespace cf
