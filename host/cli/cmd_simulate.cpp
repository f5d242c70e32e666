// `cortexfold simulate MESH --out run.h5 (--steps N | --t-end T) [--snapshot-steps ..]
//  [--snapshot-t ..] [--perturb a,b] [--config run.toml] [--set section.key=value ...]
//  [--checkpoint PATH] [--checkpoint-every N] [--checkpoint-seconds S] [--resume | --fresh]
//  [--memory-limit SIZE|off] [--input-units mm|m|um|unknown]` (and the global -q/-v)
// Loads, validates, normalises and reorders the mesh, applies M_ab, runs the growth solver
// (host/sim/run.hpp) and writes the HDF5 result (docs/hdf5-schema.md) and, next to it, its
// XDMF 3 sidecar <out without extension>.xdmf (h5::result_xdmf, for ParaView; normalised
// units) and <out without extension>.physical.xdmf, the same view in the input file's units and
// frame (write_xdmf_input_frame: ParaView's "XDMF Reader", VisIt).
// --input-units records the length unit of the mesh file's coordinates (tet mesh formats carry
// none: without it the result says "unknown", with it `cortexfold export` says which unit its
// files are in); /mesh/normalization@input_units. Default: the unit the mesh file records
// (host/io/mesh_io_units.hpp: Medit and VTU files of `mesh from-surface`), else the format's.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>

#include "host/cli/commands.hpp"
#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/log.hpp"
#include "host/core/output_path.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/mesh_io_units.hpp"
#include "host/io/xdmf.hpp"
#include "host/io/xdmf_physical.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/reorder.hpp"
#include "host/output/h5file.hpp"
#include "host/output/result.hpp"
#include "host/output/schema.hpp"
#include "host/sim/run.hpp"
#include "host/sim/sim_config.hpp"
#include "host/sim/simulation.hpp"

namespace cf::cli {

namespace {

struct SimulateArgs {
  std::string mesh, out, config, checkpoint, memory_limit, input_units;
  std::vector<double> perturb;
  long long checkpoint_every = 0;
  double checkpoint_seconds = 300;
  long long steps = -1;
  double t_end = -1;
  bool steps_given = false, t_end_given = false;
  std::vector<long long> snapshot_steps;
  std::vector<double> snapshot_t;
  std::vector<std::string> sets;
  bool snapshot_nodes = false, resume = false, fresh = false, quiet = false;
  std::string command_line;
};

void run_simulate(const SimulateArgs& a) {
  if (a.steps_given && a.t_end_given) throw UsageError("give either --steps or --t-end, not both");
  if (!a.steps_given && !a.t_end_given) throw UsageError("give --steps N or --t-end T");
  if (a.steps_given && a.steps < 0)
    throw UsageError(fmt::format("--steps {}: the number of steps must be >= 0", a.steps));
  if (a.steps_given && a.steps > kMaxRunSteps)
    throw UsageError(fmt::format("--steps {}: more than the {} steps a run may take", a.steps, kMaxRunSteps));
  if (a.t_end_given && !(std::isfinite(a.t_end) && a.t_end > 0))
    throw UsageError(fmt::format("--t-end {}: the end time must be a finite model time > 0", a.t_end));
  for (long long s : a.snapshot_steps)
    if (s < 0) throw UsageError(fmt::format("--snapshot-steps {}: steps must be >= 0", s));
  for (double t : a.snapshot_t)
    if (!(std::isfinite(t) && t >= 0))
      throw UsageError(fmt::format("--snapshot-t {}: times must be finite and >= 0", t));
  if (a.resume && a.fresh) throw UsageError("--resume and --fresh exclude each other");
  if (!a.input_units.empty() && a.input_units != "mm" && a.input_units != "m" && a.input_units != "um" &&
      a.input_units != "unknown")
    throw UsageError("--input-units '" + a.input_units +
                     "': give the length unit of the mesh file's coordinates: mm, m, um or unknown");
  if (a.checkpoint_every < 0) throw UsageError("--checkpoint-every must be >= 0");
  if (!(a.checkpoint_seconds >= 0)) throw UsageError("--checkpoint-seconds must be >= 0");
  RunSpec spec;
  if (!a.perturb.empty()) {
    if (a.perturb.size() != 2) throw UsageError("--perturb takes a,b (M_ab = diag(a, b, 1/(ab)))");
    spec.perturb_a = a.perturb[0];
    spec.perturb_b = a.perturb[1];
    perturbation_matrix(spec.perturb_a, spec.perturb_b);  // validates
  }
  if (!a.config.empty()) spec.config_toml = apply_toml_config(a.config, spec.cfg);
  for (const auto& s : a.sets) apply_config_assignment(s, spec.cfg);
  spec.out = a.out;
  spec.checkpoint = a.checkpoint.empty() ? default_checkpoint_path(a.out) : std::filesystem::path(a.checkpoint);
  // Every output refused up front (a device, a folder, the input mesh, the other output), before
  // the mesh is even read.
  std::vector<CommandPath> inputs{{a.mesh, "mesh", ""}};
  if (!a.config.empty()) inputs.push_back({a.config, "--config", ""});
  const std::filesystem::path xdmf = std::filesystem::path(a.out).replace_extension(".xdmf");
  const std::filesystem::path xdmf_input = input_frame_xdmf_path(a.out);
  check_output_paths({{spec.out, "--out", ""},
                      {spec.checkpoint, "--checkpoint", ""},
                      {xdmf, "XDMF sidecar", "give --out a name ending in .h5"},
                      {xdmf_input, "XDMF sidecar in input units", "give --out a name ending in .h5"}},
                     inputs);
  if (a.resume && !std::filesystem::exists(spec.checkpoint))
    throw UsageError("--resume: no checkpoint at " + spec.checkpoint.string() + " (give --checkpoint PATH)");
  if (!a.resume && !a.fresh && std::filesystem::exists(spec.checkpoint))
    throw UsageError("a checkpoint of an interrupted run exists at " + spec.checkpoint.string() +
                     ": add --resume to continue it, or --fresh to start over");
  spec.resume = a.resume;
  spec.memory_limit = a.memory_limit;
  const MemoryLimit limit = resolve_memory_limit(a.memory_limit);  // validates the option first

  spec.mesh = load_tet_mesh(a.mesh);
  const std::string file_units = mesh_file_units(a.mesh);  // DataError on a record of an unknown unit
  spec.norm = normalize_mesh(spec.mesh);
  reorder_for_locality(spec.mesh);
  // The memory check comes before the probe below allocates a solver: the snapshot count is
  // bounded by the requested steps and times plus steps 0 and the last.
  TetSurface surf = extract_surface(spec.mesh);
  check_run_memory(estimate_run_memory(spec.mesh.num_nodes(), spec.mesh.num_tets(), surf.surface.num_vertices(),
                                       surf.surface.num_faces(), a.snapshot_steps.size() + a.snapshot_t.size() + 2,
                                       a.snapshot_nodes),
                   limit, a.mesh);
  // dt depends on the configuration (and the mesh spacing when a is estimated): resolve it as
  // the run will, on the reference mesh (M_ab preserves volume, and a is a fixed config value
  // once estimated from the reference).
  {
    Simulation probe(spec.mesh, std::move(surf), spec.cfg);
    spec.cfg = probe.config();  // a estimated from the reference mesh, fixed for the run
    const double dt = probe.dt();
    spec.steps = a.steps_given ? a.steps : steps_to_time(a.t_end, dt, "--t-end");
    check_run_length(spec.steps, spec.mesh.num_tets(), dt);
    spec.snapshot_steps = a.snapshot_steps;
    for (double t : a.snapshot_t) {
      if (t / dt > static_cast<double>(spec.steps) + 0.5)
        throw UsageError(fmt::format("--snapshot-t {}: after the end of the run (t = {:.6g}, {} steps of dt = {:.4g})",
                                     t, static_cast<double>(spec.steps) * dt, spec.steps, dt));
      spec.snapshot_steps.push_back(std::llround(t / dt));
    }
    for (long long s : a.snapshot_steps)
      if (s > spec.steps)
        throw UsageError(fmt::format("--snapshot-steps {}: after the last step {} of the run; drop it or run longer", s,
                                     spec.steps));
  }
  spec.checkpoint_every = a.checkpoint_every;
  spec.checkpoint_seconds = a.checkpoint_seconds;
  spec.snapshot_nodes = a.snapshot_nodes;
  spec.quiet = a.quiet;
  spec.command_line = a.command_line;
  // --input-units, else the unit the mesh file records (mesh from-surface writes it), else the
  // format's (write_input_frame).
  spec.input_units = a.input_units.empty() ? file_units : a.input_units;
  RunSummary r = run_simulation(spec);
  {
    const h5::File res = h5::File::open_read(spec.out);
    Normalization norm = spec.norm;
    const h5::InputFrame frame = h5::read_input_frame(res, &norm);
    const h5::ResultXdmf view = h5::result_xdmf(res);
    write_result_sidecars(spec.out, view.entities, view.comment, norm, frame.units, frame.file);
  }
  if (!a.quiet)
    fmt::print("wrote {}: {} steps in {:.1f} s{}; GI {:.4f}, inverted {}\n", spec.out.string(), r.steps_done,
               r.wall_seconds, r.resumed_at >= 0 ? fmt::format(" (resumed at step {})", r.resumed_at) : "", r.final_gi,
               r.final_inverted);
  // The result is whole; snapshots whose diagnostics failed were warned about as they happened.
  if (r.failed_diagnostics > 0)
    spdlog::warn(
        "{}: {} snapshot(s) with a failed diagnostic (GI = NaN; see the snapshots' diagnostic_status attribute)",
        spec.out.string(), r.failed_diagnostics);
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  auto* sub = app.add_subcommand("simulate", "run the growth model on a tet mesh and write an HDF5 result");
  sub->add_option("mesh", args->mesh, "input tet mesh (Netgen/Tallinen .mesh, Medit, Gmsh .msh, VTK .vtu)")->required();
  sub->add_option("-o,--out", args->out, "output HDF5 file (written atomically at the end)")->required();
  auto* steps_opt = sub->add_option("--steps", args->steps, "number of time steps");
  auto* t_end_opt = sub->add_option("--t-end", args->t_end, "run until model time T (steps = ceil(T/dt))");
  sub->add_option("--snapshot-steps", args->snapshot_steps, "snapshot at these steps (comma-separated)")
      ->delimiter(',');
  sub->add_option("--snapshot-t", args->snapshot_t, "snapshot at these model times (rounded to steps)")->delimiter(',');
  sub->add_flag("--snapshot-nodes", args->snapshot_nodes, "also store all node positions in every snapshot");
  sub->add_option("--perturb", args->perturb, "a,b: apply M_ab = diag(a, b, 1/(ab)) to the normalised mesh first")
      ->delimiter(',')
      ->expected(2);
  sub->add_option("--checkpoint", args->checkpoint, "checkpoint file (default <out>.ckpt.h5; rewritten atomically)");
  sub->add_option("--checkpoint-every", args->checkpoint_every, "also checkpoint every N steps (0: off)");
  sub->add_option("--checkpoint-seconds", args->checkpoint_seconds,
                  "checkpoint every S seconds of wall time (default 300; 0: off)");
  sub->add_flag("--resume", args->resume, "continue from the checkpoint (bit-exact)");
  sub->add_flag("--fresh", args->fresh, "start over even if a checkpoint exists");
  sub->add_option("--config", args->config, "TOML run configuration (unknown keys are rejected)");
  sub->add_option("--set", args->sets,
                  "override one parameter, section.key=value (repeatable); keys: see docs/solver.md");
  sub->add_option("--memory-limit", args->memory_limit,
                  "memory the run may use (512M, 8G, ...; off: no check); default $CORTEXFOLD_MEMORY_LIMIT, else "
                  "the available memory (MemAvailable, cgroup limit). The run is refused up front when its estimate "
                  "exceeds it");
  sub->add_option("--input-units", args->input_units,
                  "length unit of the mesh file's coordinates, recorded in the result for `cortexfold export`: mm, m, "
                  "um or unknown (default: the unit the mesh file records -- `mesh from-surface` writes it into Medit "
                  "and VTU files of GIFTI or FreeSurfer surfaces, which are in mm -- else unknown)");
  sub->callback([args, steps_opt, t_end_opt] {
    args->quiet = !log::show_info();  // -q/--quiet, CORTEXFOLD_LOG_LEVEL (host/core/log.hpp)
    args->steps_given = steps_opt->count() > 0;
    args->t_end_given = t_end_opt->count() > 0;
    std::string cl = "cortexfold simulate " + args->mesh + " --out " + args->out;
    if (args->steps_given) cl += " --steps " + std::to_string(args->steps);
    if (args->t_end_given) cl += " --t-end " + fmt::format("{}", args->t_end);
    for (auto s : args->snapshot_steps) cl += " --snapshot-steps " + std::to_string(s);
    for (auto t : args->snapshot_t) cl += " --snapshot-t " + fmt::format("{}", t);
    if (args->snapshot_nodes) cl += " --snapshot-nodes";
    if (!args->perturb.empty()) cl += " --perturb " + fmt::format("{}", fmt::join(args->perturb, ","));
    if (!args->config.empty()) cl += " --config " + args->config;
    if (!args->input_units.empty()) cl += " --input-units " + args->input_units;
    for (const auto& s : args->sets) cl += " --set " + s;
    args->command_line = cl;
    run_simulate(*args);
  });
}

}  // namespace cf::cli
