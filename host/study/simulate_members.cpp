#include "host/study/simulate_members.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "host/core/error.hpp"
#include "host/core/log.hpp"
#include "host/core/progress.hpp"
#include "host/gen/generate.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/mesh_io_units.hpp"
#include "host/io/xdmf.hpp"
#include "host/io/xdmf_physical.hpp"
#include "host/mesh/reorder.hpp"
#include "host/output/result.hpp"
#include "host/sim/simulation.hpp"
#include "host/study/member_files.hpp"
#include "host/study/member_identity.hpp"

namespace cf {
namespace fs = std::filesystem;

StudyPrepared prepare_study(const StudyConfig& cfg, bool quiet) {
  StudyPrepared p;
  make_output_dirs(cfg.out_dir / "members");
  remove_stale_temporaries(cfg.out_dir);
  remove_stale_temporaries(cfg.out_dir / "members");
  std::string mesh_path = cfg.mesh_path;
  if (mesh_path.empty()) {
    // Generated once; later runs (resume, --member tasks, --merge) reuse the same file, so every
    // member simulates the same mesh whatever gmsh would do on another machine.
    mesh_path = (cfg.out_dir / "reference.mesh").string();
    if (!fs::exists(mesh_path)) {
      if (!quiet) spdlog::info("study: generating the reference mesh {}", mesh_path);
      TetMesh g = generate_ellipsoid(*cfg.generate);
      write_tet_mesh(g, mesh_path);
    }
  }
  p.mesh = load_tet_mesh(mesh_path);
  p.norm = normalize_mesh(p.mesh);
  reorder_for_locality(p.mesh);
  // Refused before the probe allocates a solver (host/sim/run.hpp; the limit comes from
  // --memory-limit via CORTEXFOLD_MEMORY_LIMIT, else the available memory).
  TetSurface surf = extract_surface(p.mesh);
  // compare_surfaces needs eigenpairs + 2 vertices; every member's surface has the reference's.
  const long long nv = surf.surface.num_vertices(), pairs = cfg.compare.eigen.num_pairs;
  if (nv < pairs + 2)
    throw UsageError(fmt::format(
        "{}: {} eigenpairs need at least {} surface vertices; the reference surface of {} has "
        "{}: lower analysis.eigenpairs or refine the mesh",
        cfg.eigenpairs_where.empty() ? cfg.source + ": analysis.eigenpairs (default)" : cfg.eigenpairs_where, pairs,
        pairs + 2, mesh_path, nv));
  p.run_memory =
      estimate_run_memory(p.mesh.num_nodes(), p.mesh.num_tets(), surf.surface.num_vertices(), surf.surface.num_faces(),
                          cfg.snapshot_steps.size() + cfg.snapshot_t.size() + 2, false);
  check_run_memory(p.run_memory, resolve_memory_limit(""), mesh_path);
  Simulation probe(p.mesh, std::move(surf), cfg.sim);
  p.sim = probe.config();
  p.dt = probe.dt();
  const std::vector<long long> req = requested_snapshot_steps(cfg, p.dt, "");
  if (req.empty()) throw UsageError(cfg.source + ": [snapshots] needs steps or t");
  p.steps = *std::max_element(req.begin(), req.end());
  if (p.steps <= 0) throw UsageError(cfg.source + ": [snapshots]: the last snapshot must be after step 0");
  p.snapshot_steps = resolve_snapshot_steps(req, p.steps);
  p.runs = plan_member_runs(cfg, cfg.grid.members(), p.sim, p.dt, p.steps, p.snapshot_steps);
  return p;
}

namespace {
// <member>.xdmf and <member>.physical.xdmf, the sidecars simulate writes, from the member file.
void write_member_sidecars(const fs::path& out, const StudyPrepared& p) {
  const h5::File res = h5::File::open_read(out);
  Normalization norm = p.norm;
  const h5::InputFrame frame = h5::read_input_frame(res, &norm);
  const h5::ResultXdmf view = h5::result_xdmf(res);
  write_result_sidecars(out, view.entities, view.comment, norm, frame.units, frame.file);
}
}  // namespace

void simulate_member(const StudyConfig& cfg, const StudyPrepared& p, const Member& m, const StudyOptions& opt) {
  const fs::path out = member_result_path(cfg.out_dir, m);
  const MemberLock lock(fs::path(out.string() + ".lock"), fmt::format("member {} {}", m.index, m.name()), opt.quiet);
  std::string why;
  const RunIdentity id = member_run_identity(p, m);
  if (member_matches(out, id.hash(), &why, &id)) {
    if (!opt.quiet) spdlog::info("study: member {} ({}) is complete, skipped", m.index, m.name());
    // A member completed by an older cortexfold, or whose sidecars were deleted, gets them now
    // (they are views of the member file, so rewriting them loses nothing).
    fs::path xdmf = out;
    xdmf.replace_extension(".xdmf");
    if (!fs::exists(xdmf) || !fs::exists(input_frame_xdmf_path(out))) write_member_sidecars(out, p);
    return;
  }
  if (!why.empty()) spdlog::warn("study: member {} ({}): {}; recomputed", m.index, m.name(), why);
  const MemberRun& run = p.runs.at(static_cast<size_t>(m.index));
  RunSpec spec;
  spec.mesh = p.mesh;
  spec.norm = p.norm;
  spec.cfg = run.sim;
  spec.config_toml = cfg.toml_text;
  spec.perturb_a = m.a;
  spec.perturb_b = m.b;
  spec.steps = run.steps;
  spec.snapshot_steps = run.snapshot_steps;
  spec.out = out;
  spec.checkpoint_every = cfg.checkpoint_every;
  spec.checkpoint_seconds = cfg.checkpoint_seconds;
  spec.resume = true;
  spec.restart_foreign_checkpoint = true;
  spec.quiet = opt.quiet;
  spec.label = fmt::format("member {} {}", m.index, m.name());
  spec.progress_file = member_progress_path(cfg.out_dir, m);
  spec.command_line = fmt::format("cortexfold study {} --member {}", opt.config_path, m.index);
  spec.input_units = mesh_file_units(p.mesh.source);  // as simulate: the unit the mesh file records, if any
  try {
    run_simulation(spec);
    write_member_sidecars(out, p);
  } catch (const DataError& e) {
    const std::string what = e.what();
    if (what.find(m.name()) != std::string::npos) throw;
    throw DataError(e.kind(), fmt::format("member {} ({}): {}", m.index, m.name(), what));
  }
}

void resolve_jobs(const StudyConfig& cfg, const StudyOptions& opt, const StudyPrepared& p, int pending,
                  MemberProcessSpec& spec) {
  spec.jobs = 1;
  const int threads = omp_get_max_threads();
  const long long requested = opt.jobs >= 0 ? opt.jobs : cfg.jobs;
  // Under MPI (a barrier is set) ranks are the parallelism; forking an MPI process is unsafe.
  if (opt.mpi_size > 1 || opt.barrier || opt.member >= 0 || opt.binary.empty() || pending < 2 || requested == 1) return;
  long long j = requested > 0 ? requested : threads;
  if (requested == 0) {
    const size64_t per_member = p.run_memory.total();
    const MemoryLimit limit = resolve_memory_limit("");
    if (limit.enforce && per_member > 0) j = std::min<long long>(j, std::max<long long>(1, limit.bytes / per_member));
  }
  j = std::min<long long>(j, pending);
  if (j < 2) return;
  spec.jobs = static_cast<int>(j);
  spec.threads_per_job = std::max(1, threads / spec.jobs);
  spec.binary = opt.binary;
  spec.quiet = opt.quiet;
  spec.child_log_level = std::string(log::level_name(std::max(log::level(), log::Level::Warning)));
  spec.base_args = {"study"};
  if (!opt.config_path.empty()) spec.base_args.push_back(opt.config_path);
  spec.base_args.insert(spec.base_args.end(), {"--out", fs::absolute(cfg.out_dir).string(), "--no-figures"});
}

fs::path member_progress_path(const fs::path& out_dir, const Member& m) {
  return member_result_path(out_dir, m).string() + ".progress";
}

void simulate_all_members(const StudyConfig& cfg, const StudyPrepared& p, const std::vector<Member>& members,
                          const StudyOptions& opt) {
  MemberProcessSpec jobs;
  std::vector<const Member*> pending;
  for (const Member& m : members)
    if (!member_matches(member_result_path(cfg.out_dir, m), member_run_hash(p, m))) pending.push_back(&m);
  resolve_jobs(cfg, opt, p, static_cast<int>(pending.size()), jobs);
  if (jobs.jobs > 1) {
    // Steps summed over the members: the finished ones count whole, the running ones as their
    // processes last wrote in <member>.h5.progress (RunSpec::progress_file).
    const long long steps = p.steps, members_done_before = static_cast<long long>(members.size() - pending.size());
    Progress prog("study", static_cast<long long>(members.size()) * steps, "steps", opt.quiet);
    prog.set_work_per_unit(static_cast<double>(p.mesh.num_tets()), "tet-steps");
    prog.begin(members_done_before * steps);
    long long finished = members_done_before;
    std::map<int, long long> seen_start;  // member -> step its run started from (a resumed checkpoint)
    auto extra = [&](size_t running) {
      return fmt::format("members {}/{} done, {} running", finished, members.size(), running);
    };
    if (!opt.quiet)
      spdlog::info("study: {} members to run, {} at a time as processes of {} thread(s) each", pending.size(),
                   jobs.jobs, jobs.threads_per_job);
    for (const Member* m : pending) {
      jobs.members.push_back(m->index);
      jobs.names.push_back(m->name());
      std::error_code ec;
      fs::remove(member_progress_path(cfg.out_dir, *m), ec);  // a status left by an interrupted run
    }
    auto on_done = [&](int k) {
      ++finished;
      const Member& m = members[static_cast<size_t>(k)];
      if (!seen_start.count(k)) seen_start[k] = 0;
      if (!opt.quiet)
        spdlog::info("study: member {} ({}) finished; {}/{} members done", k, m.name(), finished, members.size());
    };
    auto on_tick = [&](const std::vector<int>& running) {
      long long done = finished * steps;
      for (int k : running) {
        const auto s = read_progress_status(member_progress_path(cfg.out_dir, members[static_cast<size_t>(k)]));
        if (!s) continue;
        if (!seen_start.count(k)) {
          seen_start[k] = s->start_step;
          prog.add_before(s->start_step);  // steps of an earlier session are no work of this one
        }
        done += std::min(s->steps_done, steps);
      }
      prog.update(done, extra(running.size()));
    };
    run_member_processes(jobs, on_done, on_tick);
    prog.update(static_cast<long long>(members.size()) * steps, extra(0));
    prog.finish(extra(0));
    return;
  }
  Progress prog("study", static_cast<long long>(members.size()), "members", opt.quiet, 0.0);
  long long done = 0;
  for (const Member& m : members) {
    if (m.index % opt.mpi_size == opt.mpi_rank) simulate_member(cfg, p, m, opt);
    prog.update(++done, m.name());
  }
  prog.finish();
}

}  // namespace cf
