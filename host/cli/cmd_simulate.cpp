// `cortexfold simulate MESH --out run.h5 [--steps N | --t-end T] [--snapshot-steps ..]
//  [--snapshot-t ..] [--perturb AMP,SEED] [--config run.toml] [--set section.key=value ...]
//  [--checkpoint PATH --checkpoint-every N] [--resume PATH]`
// Loads, validates, normalises and reorders the mesh, runs the growth solver and writes the
// HDF5 result (docs/hdf5-schema.md): provenance, the resolved config (TOML as given + JSON
// with every default), /mesh, and one snapshot per requested step (always step 0 and the last).
#include <omp.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "host/analysis/convex_hull.hpp"
#include "host/cli/commands.hpp"
#include "host/core/error.hpp"
#include "host/io/mesh_io.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/reorder.hpp"
#include "host/output/h5file.hpp"
#include "host/output/schema.hpp"
#include "host/sim/checkpoint.hpp"
#include "host/sim/sim_config.hpp"
#include "host/sim/simulation.hpp"

namespace cf::cli {

namespace {

struct SimulateArgs {
  std::string mesh, out, config, perturb, checkpoint, resume;
  long long checkpoint_every = 0;
  long long steps = -1;
  double t_end = -1;
  std::vector<long long> snapshot_steps;
  std::vector<double> snapshot_t;
  std::vector<std::string> sets;
  bool snapshot_nodes = false;
  std::string command_line;
};

h5::SnapshotRecord make_record(Simulation& sim, bool with_nodes) {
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
  const auto shape = analysis::global_shape(s);
  r.area = shape.area;
  r.volume = shape.volume;
  r.gi = shape.gyrification_index;
  r.surface_positions = s.V;
  if (with_nodes) r.node_positions = sim.node_positions();
  return r;
}

void run_simulate(const SimulateArgs& a) {
  if (a.steps >= 0 && a.t_end >= 0) throw UsageError("give either --steps or --t-end, not both");
  if (a.steps < 0 && a.t_end < 0) throw UsageError("give --steps N or --t-end T");
  SimConfig cfg;
  std::string toml_text;
  if (!a.config.empty()) toml_text = apply_toml_config(a.config, cfg);
  for (const auto& s : a.sets) apply_config_assignment(s, cfg);

  TetMesh mesh = load_tet_mesh(a.mesh);
  const Normalization norm = normalize_mesh(mesh);
  reorder_for_locality(mesh);
  TetSurface surf = extract_surface(mesh);
  Simulation sim(mesh, surf, cfg);
  const real_t dt = sim.dt();
  const long long nsteps = a.steps >= 0 ? a.steps : static_cast<long long>(std::ceil(a.t_end / dt - 1e-9));

  if (!a.resume.empty()) {
    if (!a.perturb.empty()) throw UsageError("--perturb applies to a fresh start, not to --resume");
    read_checkpoint(a.resume, sim);
    spdlog::info("resumed from {} at step {} (t = {:.6g})", a.resume, sim.step_count(), sim.time());
  }
  if (a.checkpoint_every < 0) throw UsageError("--checkpoint-every must be >= 0");
  if (a.checkpoint_every > 0 && a.checkpoint.empty()) throw UsageError("--checkpoint-every needs --checkpoint PATH");
  if (!a.perturb.empty()) {
    // AMP,SEED: uniform random displacement in [-AMP a, AMP a]^3 of every node, seeded
    const auto comma = a.perturb.find(',');
    double amp = 0;
    unsigned long long seed = 0;
    try {
      amp = std::stod(a.perturb.substr(0, comma));
      seed = comma == std::string::npos ? 0 : std::stoull(a.perturb.substr(comma + 1));
    } catch (const std::exception&) {
      throw UsageError("--perturb '" + a.perturb + "': expected AMP,SEED (amplitude in mesh spacings, integer seed)");
    }
    if (!(amp >= 0 && amp < 0.5)) throw UsageError("--perturb: AMP must be in [0, 0.5) mesh spacings");
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(-amp * cfg.solver.a, amp * cfg.solver.a);
    auto x = sim.solver().x();
    for (auto& v : x) v += U(rng);
    sim.solver().set_state(x, sim.solver().v(), 0.0, 0);
  }

  std::set<long long> snaps{sim.step_count(), nsteps};
  for (long long s : a.snapshot_steps) {
    if (s < 0) throw UsageError("--snapshot-steps: steps must be >= 0");
    if (s <= nsteps) snaps.insert(s);
  }
  for (double t : a.snapshot_t) {
    if (t < 0) throw UsageError("--snapshot-t: times must be >= 0");
    const long long s = std::llround(t / dt);
    if (s <= nsteps) snaps.insert(s);
  }

  auto f = h5::File::create(a.out);
  h5::write_provenance(f, a.command_line, omp_get_max_threads());
  h5::write_config(f, toml_text, sim_config_to_json(sim.config()));
  h5::write_mesh_group(f, mesh, norm, &surf);
  spdlog::info("{}: {} nodes, {} tets, {} surface vertices; dt = {:.4g}, {} steps to t = {:.4g}; scatter {} ({} colours), "
               "kernels {}",
               a.mesh, mesh.num_nodes(), mesh.num_tets(), surf.surface.num_vertices(), dt, nsteps, nsteps * dt,
               scatter_variant_name(cfg.solver.scatter), sim.solver().schedule().num_colours(), sim.solver().kernel_isa());
  const long long every = a.checkpoint_every;
  long long next_ck = every > 0 ? (sim.step_count() / every + 1) * every : std::numeric_limits<long long>::max();
  for (long long target : snaps) {
    if (target < sim.step_count()) continue;
    while (sim.step_count() < target) {
      const long long stop = std::min(target, next_ck);
      sim.step(static_cast<int>(stop - sim.step_count()));
      if (sim.step_count() == next_ck) {
        write_checkpoint(a.checkpoint, sim);
        next_ck += every;
      }
    }
    const auto rec = make_record(sim, a.snapshot_nodes);
    h5::write_snapshot(f, rec);
    f.flush();
    spdlog::info("snapshot step {} t = {:.5g}: inverted {}, GI {:.4f}, E_el {:.4g}, E_kin {:.3g}", rec.step, rec.t,
                 rec.inverted, rec.gi, rec.elastic_energy, rec.kinetic_energy);
  }
  f.commit();
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  auto* sub = app.add_subcommand("simulate", "run the growth model on a tet mesh and write an HDF5 result");
  sub->add_option("mesh", args->mesh, "input tet mesh (Netgen/Tallinen .mesh, Medit, Gmsh .msh, VTK)")->required();
  sub->add_option("--out", args->out, "output HDF5 file")->required();
  sub->add_option("--steps", args->steps, "number of time steps");
  sub->add_option("--t-end", args->t_end, "run until model time T (steps = ceil(T/dt))");
  sub->add_option("--snapshot-steps", args->snapshot_steps, "snapshot at these steps (comma-separated)")->delimiter(',');
  sub->add_option("--snapshot-t", args->snapshot_t, "snapshot at these model times (rounded to steps)")->delimiter(',');
  sub->add_flag("--snapshot-nodes", args->snapshot_nodes, "also store all node positions in every snapshot");
  sub->add_option("--perturb", args->perturb, "AMP,SEED: random initial displacement of AMP mesh spacings");
  sub->add_option("--checkpoint", args->checkpoint, "checkpoint file (rewritten atomically)");
  sub->add_option("--checkpoint-every", args->checkpoint_every, "write the checkpoint every N steps");
  sub->add_option("--resume", args->resume, "continue from a checkpoint (same mesh and configuration)");
  sub->add_option("--config", args->config, "TOML run configuration (unknown keys are rejected)");
  sub->add_option("--set", args->sets,
                  "override one parameter, section.key=value (repeatable); keys: see docs/solver.md");
  sub->callback([args] {
    // the command line as parsed (CLI11 keeps no copy of argv)
    std::string cl = "cortexfold simulate " + args->mesh + " --out " + args->out;
    if (args->steps >= 0) cl += " --steps " + std::to_string(args->steps);
    if (args->t_end >= 0) cl += " --t-end " + fmt::format("{}", args->t_end);
    for (auto s : args->snapshot_steps) cl += " --snapshot-steps " + std::to_string(s);
    for (auto t : args->snapshot_t) cl += " --snapshot-t " + fmt::format("{}", t);
    if (args->snapshot_nodes) cl += " --snapshot-nodes";
    if (!args->perturb.empty()) cl += " --perturb " + args->perturb;
    if (!args->config.empty()) cl += " --config " + args->config;
    if (!args->checkpoint.empty()) cl += " --checkpoint " + args->checkpoint;
    if (args->checkpoint_every > 0) cl += " --checkpoint-every " + std::to_string(args->checkpoint_every);
    if (!args->resume.empty()) cl += " --resume " + args->resume;
    for (const auto& s : args->sets) cl += " --set " + s;
    args->command_line = cl;
    run_simulate(*args);
  });
}

}  // namespace cf::cli
