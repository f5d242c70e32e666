#include "host/sim/run.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>

#include "host/analysis/convex_hull.hpp"
#include "host/core/error.hpp"
#include "host/core/output_path.hpp"
#include "host/core/progress.hpp"
#include "host/core/signals.hpp"
#include "host/output/h5file.hpp"
#include "host/output/result.hpp"
#include "host/output/schema.hpp"
#include "host/sim/checkpoint.hpp"
#include "host/sim/run_identity.hpp"
#include "host/sim/simulation.hpp"

namespace cf {
namespace fs = std::filesystem;

Eigen::Matrix3d perturbation_matrix(double a, double b) {
  if (!(std::isfinite(a) && std::isfinite(b) && a > 0 && b > 0))
    throw UsageError(fmt::format("perturbation a = {}, b = {}: both must be finite and > 0", a, b));
  // Each axis factor, 1/(ab) included, within [1/kMaxPerturbation, kMaxPerturbation]: beyond it
  // the normalised mesh is stretched past anything the solver's mesh spacing and time step (set
  // on the reference mesh) can follow, and a*b may overflow or underflow.
  constexpr double kMaxPerturbation = 1e3;
  const double ab = a * b, c = 1.0 / ab;
  for (const auto& [name, v] : {std::pair<const char*, double>{"a", a}, {"b", b}, {"1/(ab)", c}})
    if (!(std::isfinite(v) && v >= 1 / kMaxPerturbation && v <= kMaxPerturbation))
      throw UsageError(
          fmt::format("perturbation a = {}, b = {}: {} = {:.3g} is outside [{:g}, {:g}], the range of "
                      "axis factors M_ab = diag(a, b, 1/(ab)) may have; give factors near 1 (the "
                      "paper's grid is 0.9 to 1.1)",
                      a, b, name, v, 1 / kMaxPerturbation, kMaxPerturbation));
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  M(0, 0) = a;
  M(1, 1) = b;
  M(2, 2) = 1.0 / (a * b);
  return M;
}

std::vector<long long> resolve_snapshot_steps(const std::vector<long long>& requested, long long steps) {
  std::vector<long long> s{0, steps};
  for (long long r : requested) {
    if (r < 0) throw UsageError(fmt::format("snapshot step {} is negative", r));
    if (r > steps)
      throw UsageError(
          fmt::format("snapshot step {} is after the last step {} of the run; drop it or run longer", r, steps));
    s.push_back(r);
  }
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

namespace {
std::string cpu_time_text(double seconds) {
  if (seconds >= 365.25 * 86400) return fmt::format("{:.3g} CPU-years", seconds / (365.25 * 86400));
  if (seconds >= 86400) return fmt::format("{:.3g} CPU-days", seconds / 86400);
  if (seconds >= 3600) return fmt::format("{:.3g} CPU-hours", seconds / 3600);
  return fmt::format("{:.3g} CPU-seconds", seconds);
}
}  // namespace

long long steps_to_time(double t_end, double dt, const std::string& what) {
  if (!(std::isfinite(t_end) && t_end > 0))
    throw UsageError(fmt::format("{} {}: the end time must be a finite model time > 0", what, t_end));
  const double n = std::ceil(t_end / dt - 1e-9);
  if (!(n <= static_cast<double>(kMaxRunSteps)))
    throw UsageError(
        fmt::format("{} {} with dt = {:.4g} is {:.3g} steps, more than the {} a run may take; give a "
                    "shorter time or a larger mechanics.dt / dt_factor",
                    what, t_end, dt, t_end / dt, kMaxRunSteps));
  return static_cast<long long>(n);
}

void check_run_length(long long steps, index_t tets, double dt) {
  const double work = static_cast<double>(steps) * static_cast<double>(tets);
  if (steps <= kMaxRunSteps && work <= kMaxRunTetSteps) return;
  throw UsageError(fmt::format(
      "{} steps (dt = {:.4g}, to t = {:.4g}) on {} tets is {:.3g} tet-steps, about {} at {:.0e} tet-steps per "
      "CPU-second; a run may take at most {} steps and {:.0e} tet-steps: give fewer steps, a shorter --t-end, or a "
      "coarser mesh",
      steps, dt, static_cast<double>(steps) * dt, tets, work, cpu_time_text(work / kTetStepsPerCpuSecond),
      kTetStepsPerCpuSecond, kMaxRunSteps, kMaxRunTetSteps));
}

fs::path default_checkpoint_path(const fs::path& out) {
  fs::path p = out;
  p += ".ckpt.h5";
  return p;
}

RunMemoryEstimate estimate_run_memory(index_t nodes, index_t tets, index_t surface_vertices, index_t surface_faces,
                                      std::size_t num_snapshots, bool snapshot_nodes) {
  // Byte counts of the containers named in run.hpp (doubles 8 B, index_t 4 B), in int64.
  const size64_t N = nodes, T = tets, S = surface_vertices, F = surface_faces;
  const size64_t tet_mesh = 28 * N + 24 * T + 12 * F;    // nodes, node ids | tets, tet ids, domains | file triangles
  const size64_t tet_surface = 4 * N + 52 * S + 16 * F;  // node_to_surf | V, normals, surf_to_node | F, face_tet
  const size64_t solver_mesh = 64 * N + 16 * T + 4 * S + 12 * F;  // x0, depth, gr, node_normal | tets | ...
  RunMemoryEstimate e;
  e.solver = estimate_solver_bytes(nodes, tets, surface_vertices);
  e.host = 3 * tet_mesh + 2 * tet_surface + 8 * N + solver_mesh + std::max(24 * N, 16 * T);
  e.snapshots = static_cast<size64_t>(num_snapshots) * (24 * S + (snapshot_nodes ? 24 * N : 0));
  return e;
}

std::string format_bytes(size64_t b) {
  const double x = static_cast<double>(b);
  if (b >= (size64_t{1} << 30)) return fmt::format("{:.2f} GiB", x / static_cast<double>(size64_t{1} << 30));
  if (b >= (size64_t{1} << 20)) return fmt::format("{:.1f} MiB", x / static_cast<double>(size64_t{1} << 20));
  if (b >= (size64_t{1} << 10)) return fmt::format("{:.1f} KiB", x / 1024.0);
  return fmt::format("{} B", b);
}

std::string describe_run_memory(const RunMemoryEstimate& est, std::size_t num_snapshots, const MemoryLimit& limit) {
  return fmt::format("estimated memory {} (solver {}, mesh and setup {}, {} snapshots {}); {}",
                     format_bytes(est.total()), format_bytes(est.solver), format_bytes(est.host), num_snapshots,
                     format_bytes(est.snapshots),
                     limit.enforce ? fmt::format("limit {} ({})", format_bytes(limit.bytes), limit.source)
                                   : std::string("no memory limit checked"));
}

void check_run_memory(const RunMemoryEstimate& est, const MemoryLimit& limit, const std::string& what) {
  if (!limit.enforce || est.total() <= limit.bytes) return;
  throw DataError(
      "memory", fmt::format("{}: the run needs about {} (solver {}, mesh and setup {}, snapshots {}) but {} allows {}; "
                            "use a coarser mesh, fewer snapshots (or no --snapshot-nodes), a machine with more "
                            "memory, or override the check with --memory-limit SIZE|off (or CORTEXFOLD_MEMORY_LIMIT)",
                            what, format_bytes(est.total()), format_bytes(est.solver), format_bytes(est.host),
                            format_bytes(est.snapshots), limit.source, format_bytes(limit.bytes)));
}

namespace {

// The test hook of the diagnostic-failure path: CORTEXFOLD_TEST_FAIL_DIAGNOSTIC=<step> makes
// the convex hull (GI) of the snapshot at that step fail as a real hull failure would.
bool diagnostic_fault_injected(long long step) {
  const char* env = std::getenv("CORTEXFOLD_TEST_FAIL_DIAGNOSTIC");
  return env && *env && std::to_string(step) == env;
}

// The per-snapshot diagnostics (area, volume, GI) never end the run: when one fails (the convex
// hull of a nearly coplanar surface, say), the value is NaN, the reason goes to *failure, and
// the snapshot is stored with its positions and every other number.
h5::SnapshotRecord make_record(Simulation& sim, bool with_nodes, std::string* failure) {
  h5::SnapshotRecord r;
  r.step = sim.step_count();
  r.t = sim.time();
  r.dt = sim.dt();
  r.alpha = sim.alpha();
  r.H = sim.H();
  r.kinetic_energy = sim.kinetic_energy();
  r.elastic_energy = sim.elastic_energy();
  r.inverted = sim.inverted_count();
  const SurfaceMesh s = sim.current_surface();
  try {
    if (diagnostic_fault_injected(r.step))
      throw NumericalError("convex hull: failure injected by CORTEXFOLD_TEST_FAIL_DIAGNOSTIC");
    const auto shape = analysis::global_shape(s);
    r.area = shape.area;
    r.volume = shape.volume;
    r.gi = shape.gyrification_index;
  } catch (const std::exception& e) {
    // Area and volume need no hull: the sums of analysis::global_shape.
    double area = 0, volume = 0;
    for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
      const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
      area += 0.5 * (b - a).cross(c - a).norm();
      volume += a.dot(b.cross(c)) / 6.0;
    }
    r.area = area;
    r.volume = volume;
    r.gi = std::numeric_limits<double>::quiet_NaN();
    *failure = std::string("FAILED gi: ") + e.what();
  }
  r.surface_positions = s.V;
  if (with_nodes) r.node_positions = sim.node_positions();
  return r;
}

h5::PerturbationRecord perturbation_record(double a, double b) {
  h5::PerturbationRecord p;
  p.a = a;
  p.b = b;
  p.M = perturbation_matrix(a, b);
  p.M_inv = p.M.inverse();
  return p;
}

// Failed diagnostics of the snapshots: their diagnostic_status (docs/hdf5-schema.md §2.4).
void write_diagnostic_failures(h5::File& f, const std::map<long long, std::string>& failures) {
  for (const auto& [step, why] : failures) h5::write_diagnostic_status(f, step, why);
}

void write_checkpoint_file(const fs::path& path, const Simulation& sim, const RunSpec& spec,
                           const std::vector<h5::SnapshotRecord>& snaps,
                           const std::map<long long, std::string>& failures, const RunIdentity& id) {
  auto f = h5::File::create(path);
  h5::CheckpointState state = checkpoint_state(sim);
  state.identity = id.record();
  h5::write_checkpoint(f, state, sim.solver().x(), sim.solver().v(),
                       perturbation_record(spec.perturb_a, spec.perturb_b), spec.steps, snaps);
  write_diagnostic_failures(f, failures);
  f.commit();
}

// Refuses (or, with spec.restart_foreign_checkpoint, reports for a fresh start) a checkpoint
// written by another run: its identity must equal this run's, key for key.
bool checkpoint_belongs_to_run(const h5::File& f, const RunIdentity& id, const RunSpec& spec) {
  const fs::path& ckpt = f.path();
  const std::optional<RunIdentity> stored = stored_run_identity(f);
  std::string why;
  if (!stored)
    why = "it records no run identity (written by an older cortexfold)";
  else if (stored->hash() != id.hash())
    why = "it belongs to another run: " + describe_identity_difference(*stored, id, "the checkpoint", "this run");
  if (why.empty()) return true;
  if (spec.restart_foreign_checkpoint) {
    spdlog::warn("{}: checkpoint {} not resumed, {}; starting over", spec.label, ckpt.string(), why);
    return false;
  }
  throw UsageError(
      fmt::format("{}: cannot resume: {}; rerun with the options and configuration of that run, or give "
                  "--fresh to start over (the checkpoint is then replaced)",
                  ckpt.string(), why));
}

}  // namespace

RunSummary run_simulation(const RunSpec& spec) {
  const auto t0 = std::chrono::steady_clock::now();
  install_stop_handlers();
  const fs::path ckpt = spec.checkpoint.empty() ? default_checkpoint_path(spec.out) : spec.checkpoint;
  check_output_paths({{spec.out, "--out", ""}, {ckpt, "--checkpoint", ""}},
                     {{spec.mesh.source.empty() ? fs::path() : fs::path(spec.mesh.source), "mesh", ""}});
  // Temporaries of writers killed mid-write (SIGKILL during a checkpoint): never resumed from.
  remove_stale_temporaries_in(ckpt.parent_path().empty() ? fs::path(".") : ckpt.parent_path(),
                              ckpt.filename().string());
  remove_stale_temporaries_in(spec.out.parent_path().empty() ? fs::path(".") : spec.out.parent_path(),
                              spec.out.filename().string());

  // The member's anatomy: M_ab applied to the normalised reference nodes.
  TetMesh mesh = spec.mesh;
  const Eigen::Matrix3d M = perturbation_matrix(spec.perturb_a, spec.perturb_b);
  for (Eigen::Index i = 0; i < mesh.nodes.rows(); ++i)
    mesh.nodes.row(i) = (M * mesh.nodes.row(i).transpose()).transpose();
  TetSurface surf = extract_surface(mesh);
  const std::vector<long long> snap_steps = resolve_snapshot_steps(spec.snapshot_steps, spec.steps);
  // Estimated and checked before the solver state is allocated.
  {
    const RunMemoryEstimate mem = estimate_run_memory(mesh.num_nodes(), mesh.num_tets(), surf.surface.num_vertices(),
                                                      surf.surface.num_faces(), snap_steps.size(), spec.snapshot_nodes);
    const MemoryLimit lim = resolve_memory_limit(spec.memory_limit);
    if (!spec.quiet) spdlog::info("{}: {}", spec.label, describe_run_memory(mem, snap_steps.size(), lim));
    check_run_memory(mem, lim, mesh.source.empty() ? spec.label : mesh.source);
  }
  const RunIdentity identity = run_identity(spec);
  Simulation sim(mesh, surf, spec.cfg);

  std::vector<h5::SnapshotRecord> snaps;
  std::map<long long, std::string> diag_failures;  // step -> diagnostic_status of failed snapshots
  RunSummary summary;
  std::optional<h5::File> resumed;
  if (spec.resume && fs::exists(ckpt)) {
    resumed.emplace(h5::File::open_read(ckpt));
    if (!checkpoint_belongs_to_run(*resumed, identity, spec)) resumed.reset();
  }
  if (resumed) {
    const h5::File& f = *resumed;
    const h5::PerturbationRecord cp = h5::read_perturbation(f);
    const double ca = cp.a, cb = cp.b;
    if (ca != spec.perturb_a || cb != spec.perturb_b)
      throw DataError("checkpoint-mismatch", fmt::format("{}: checkpoint of perturbation a = {}, b = {}, this run has "
                                                         "a = {}, b = {}; remove the checkpoint or fix the run",
                                                         ckpt.string(), ca, cb, spec.perturb_a, spec.perturb_b));
    read_checkpoint_group(f, sim);
    for (long long s : h5::list_snapshots(f)) {
      snaps.push_back(h5::read_snapshot(f, s, true));
      if (auto why = h5::read_diagnostic_status(f, s)) diag_failures[s] = *why;
    }
    summary.resumed_at = sim.step_count();
    if (!spec.quiet)
      spdlog::info("{}: resumed from {} at step {} (t = {:.6g})", spec.label, ckpt.string(), sim.step_count(),
                   sim.time());
    resumed.reset();  // closed before the checkpoint is rewritten
  }
  if (sim.step_count() > spec.steps)
    throw DataError("checkpoint-mismatch", fmt::format("{}: checkpoint is at step {}, beyond this run's {} steps",
                                                       ckpt.string(), sim.step_count(), spec.steps));
  if (!spec.quiet) {
    spdlog::info(
        "{}: {} nodes, {} tets, {} surface vertices; a = {:.4g}, dt = {:.4g}, {} steps to t = {:.4g}; "
        "perturbation a = {}, b = {}; {} threads, scatter {} ({} colours), kernels {}",
        spec.label, mesh.num_nodes(), mesh.num_tets(), surf.surface.num_vertices(), sim.config().solver.a, sim.dt(),
        spec.steps, static_cast<double>(spec.steps) * sim.dt(), spec.perturb_a, spec.perturb_b, omp_get_max_threads(),
        scatter_variant_name(sim.config().solver.scatter), sim.solver().schedule().num_colours(),
        sim.solver().kernel_isa());
  }

  Progress progress(spec.label, spec.steps, "steps", spec.quiet);
  auto last_ck = std::chrono::steady_clock::now();
  const long long start_step = sim.step_count();
  progress.begin(start_step);
  progress.set_work_per_unit(static_cast<double>(mesh.num_tets()), "tet-steps");
  const auto progress_t0 = std::chrono::steady_clock::now();
  auto last_status = progress_t0 - std::chrono::hours(1);  // the first status right after the first steps
  auto write_status = [&] {
    if (spec.progress_file.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_status < std::chrono::seconds(2)) return;
    last_status = now;
    write_progress_status(spec.progress_file, {sim.step_count(), spec.steps, start_step, mesh.num_tets(),
                                               std::chrono::duration<double>(now - progress_t0).count()});
  };
  auto have_snapshot = [&](long long s) {
    return std::any_of(snaps.begin(), snaps.end(), [&](const h5::SnapshotRecord& r) { return r.step == s; });
  };
  constexpr long long kPollSteps = 50;  // signal / progress / wall-clock checkpoint granularity
  // A snapshot is taken right after the step that reaches it, before any checkpoint of that
  // step, so a checkpoint always holds every snapshot up to its step and a resumed run never
  // snapshots a freshly restored state (whose derived per-node quantities, e.g. the grown
  // nodal volumes behind the kinetic energy, are only refreshed by the next step).
  auto snapshot_if_due = [&] {
    const long long now = sim.step_count();
    if (std::binary_search(snap_steps.begin(), snap_steps.end(), now) && !have_snapshot(now)) {
      std::string failure;
      snaps.push_back(make_record(sim, spec.snapshot_nodes, &failure));
      const auto& r = snaps.back();
      if (!failure.empty()) {
        diag_failures[r.step] = failure;
        spdlog::warn("{}: snapshot step {}: {}; the snapshot is kept with GI = NaN and the run goes on", spec.label,
                     r.step, failure);
      }
      if (!spec.quiet)
        spdlog::info("{}: snapshot step {} t = {:.5g}: GI {:.4f}, inverted {}, E_el {:.4g}, E_kin {:.3g}", spec.label,
                     r.step, r.t, r.gi, r.inverted, r.elastic_energy, r.kinetic_energy);
    }
  };
  if (sim.step_count() == 0) snapshot_if_due();
  for (;;) {
    const long long now = sim.step_count();
    if (now >= spec.steps) break;
    long long target = std::min(spec.steps, now + kPollSteps);
    auto next_snap = std::upper_bound(snap_steps.begin(), snap_steps.end(), now);
    if (next_snap != snap_steps.end()) target = std::min(target, *next_snap);
    if (spec.checkpoint_every > 0) target = std::min(target, (now / spec.checkpoint_every + 1) * spec.checkpoint_every);
    sim.step(static_cast<int>(target - now));
    snapshot_if_due();
    progress.update(sim.step_count(), fmt::format("t={:.4f}", sim.time()));
    write_status();

    const bool by_count = spec.checkpoint_every > 0 && sim.step_count() % spec.checkpoint_every == 0;
    const bool by_time =
        spec.checkpoint_seconds > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_ck).count() >= spec.checkpoint_seconds;
    const int sig = stop_requested();
    if ((by_count || by_time || sig) && sim.step_count() < spec.steps) {
      write_checkpoint_file(ckpt, sim, spec, snaps, diag_failures, identity);
      last_ck = std::chrono::steady_clock::now();
    }
    if (sig) {
      progress.finish("interrupted");
      throw Interrupted(fmt::format("{}: stopped by signal {} at step {} (t = {:.6g}); checkpoint written to {}; "
                                    "rerun the same command to resume",
                                    spec.label, sig, sim.step_count(), sim.time(), ckpt.string()),
                        sig);
    }
  }
  progress.finish(fmt::format("t={:.4f}", sim.time()));

  std::sort(snaps.begin(), snaps.end(), [](const auto& x, const auto& y) { return x.step < y.step; });
  auto f = h5::File::create(spec.out);
  h5::ResultHeader header;
  header.command_line = spec.command_line;
  header.omp_threads = omp_get_max_threads();
  header.config = {spec.config_toml, sim_config_to_json(sim.config())};
  header.perturbation = perturbation_record(spec.perturb_a, spec.perturb_b);
  header.total_steps = spec.steps;
  header.identity = identity.record();
  header.input_units = spec.input_units;
  h5::write_result(f, header, spec.mesh, spec.norm, surf, snaps);
  write_diagnostic_failures(f, diag_failures);
  f.commit();
  std::error_code ec;
  fs::remove(ckpt, ec);  // the result is whole: the checkpoint is no longer needed
  if (!spec.progress_file.empty()) fs::remove(spec.progress_file, ec);

  summary.steps_done = spec.steps - start_step;
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.final_gi = snaps.empty() ? 0 : snaps.back().gi;
  summary.final_inverted = snaps.empty() ? 0 : snaps.back().inverted;
  summary.failed_diagnostics = static_cast<long long>(diag_failures.size());
  return summary;
}

}  // namespace cf
