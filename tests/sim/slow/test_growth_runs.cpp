// Slow validation runs of the growth model with the default configuration (label slow).
//   DefaultStudyMesh: the study's graded gmsh ellipsoid folds: GI >= 1.05 at t = 0.5.
//   RealMeshes: dhcp_fetal_brain.mesh and sphere5.mesh run from t = 0 to 1 without NaN,
//   runaway speed or inverted nodal volume (Simulation::step throws NumericalError on each),
//   with a bounded number of inverted elements.
// Each prints its numbers (GI, inverted counts, wall time) as greppable "RESULT" lines.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "host/analysis/convex_hull.hpp"
#include "host/gen/generate.hpp"
#include "host/io/mesh_io.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/reorder.hpp"
#include "host/sim/simulation.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

double wall_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct RunSummary {
  index_t max_inverted = 0;  ///< max over steps of the inverted tet count
  double gi = 0;             ///< GI at the end
  double max_speed = 0;      ///< max over steps of max |v|
};

// Runs sim until t_end in chunks, tracking the worst inverted count and speed.
RunSummary run_to(Simulation& sim, double t_end) {
  RunSummary r;
  while (sim.time() < t_end) {
    const int left = static_cast<int>(std::ceil((t_end - sim.time()) / sim.dt()));
    sim.step(std::max(1, std::min(left, 50)));  // throws NumericalError on a blow-up
    r.max_inverted = std::max(r.max_inverted, sim.inverted_count());
    r.max_speed = std::max(r.max_speed, static_cast<double>(sim.solver().stats().max_speed));
  }
  r.gi = analysis::global_shape(sim.current_surface()).gyrification_index;
  return r;
}

TEST(GrowthRunSlow, DefaultStudyMeshFoldsByHalfTime) {
  const auto t0 = std::chrono::steady_clock::now();
  EllipsoidSpec spec;
  spec.a = 1.0;
  spec.b = 0.8;
  spec.c = 0.65;
  spec.h = 0.028;
  spec.h_core = 0.1;
  spec.fine_depth = 0.126;
  spec.grade_width = 0.18;
  spec.algorithm3d = 1;  // Delaunay: deterministic
  TetMesh mesh = generate_ellipsoid(spec);
  normalize_mesh(mesh);
  reorder_for_locality(mesh);
  const double t_mesh = wall_since(t0);
  Simulation sim(mesh, SimConfig{});
  const double gi0 = analysis::global_shape(sim.current_surface()).gyrification_index;
  const RunSummary r = run_to(sim, 0.5);
  std::printf(
      "RESULT study_mesh nodes=%d tets=%d a=%.4g dt=%.4g steps=%lld GI0=%.4f GI(0.5)=%.4f max_inverted=%d "
      "mesh_s=%.1f wall_s=%.1f isa=%s\n",
      mesh.num_nodes(), mesh.num_tets(), sim.setup_info().a, sim.dt(), static_cast<long long>(sim.step_count()), gi0,
      r.gi, r.max_inverted, t_mesh, wall_since(t0), sim.solver().kernel_isa());
  EXPECT_LT(gi0, 1.01);  // a smooth ellipsoid
  EXPECT_GE(r.gi, 1.05);
  EXPECT_LT(r.max_inverted, mesh.num_tets() / 100);
}

void run_real_mesh(const std::string& path, const char* name) {
  const auto t0 = std::chrono::steady_clock::now();
  TetMesh mesh = load_tet_mesh(path);
  normalize_mesh(mesh);
  reorder_for_locality(mesh);
  Simulation sim(mesh, SimConfig{});
  const double gi0 = analysis::global_shape(sim.current_surface()).gyrification_index;
  const RunSummary r = run_to(sim, 1.0);
  const index_t inv_end = sim.inverted_count();
  std::printf(
      "RESULT %s nodes=%d tets=%d a=%.4g steps=%lld GI0=%.4f GI(1)=%.4f inverted_end=%d max_inverted=%d "
      "max_speed=%.3g wall_s=%.1f\n",
      name, mesh.num_nodes(), mesh.num_tets(), sim.setup_info().a, static_cast<long long>(sim.step_count()), gi0, r.gi,
      inv_end, r.max_inverted, r.max_speed, wall_since(t0));
  // no NaN / runaway / inverted nodal volume: step() would have thrown
  EXPECT_GE(sim.time(), 1.0);
  // bounded element inversion: well below 1 % of the tets at any step
  EXPECT_LT(r.max_inverted, mesh.num_tets() / 100);
  // the velocity stays far below the runaway bound (0.5 a per step)
  EXPECT_LT(r.max_speed * sim.dt(), 0.5 * sim.setup_info().a);
  // growth expands the surface: it folds or at least wrinkles, never shrinks into a sphere
  EXPECT_GT(r.gi, gi0);
}

TEST(GrowthRunSlow, DhcpFetalBrainRunsToTimeOne) {
  CF_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  run_real_mesh(path, "dhcp_fetal_brain");
}

TEST(GrowthRunSlow, Sphere5RunsToTimeOne) {
  CF_REQUIRE_SHARED(path, "sphere5.mesh");
  run_real_mesh(path, "sphere5");
}

}  // namespace
}  // namespace cf
