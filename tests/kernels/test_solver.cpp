// The explicit growth solver on hand-made meshes: forces vs energy gradient, invariances,
// growth relaxation, energy conservation, scatter variants and determinism.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <random>

#include "fixtures.hpp"
#include "kernels/solver.hpp"

namespace cf {
namespace {

using test::expect_forces_are_energy_gradient;
using test::make_box;
using test::max_abs;
using test::perturbed;
using test::test_params;

double total_volume(const GrowthSolver& s, const SolverMesh& m) {
  double V = 0;
  const auto& x = s.x();
  for (size_t e = 0; e < m.tets.size() / 4; ++e) {
    Vec3 X[4];
    for (int a = 0; a < 4; ++a) {
      const size_t n = static_cast<size_t>(m.tets[4 * e + a]);
      X[a] = Vec3(x[3 * n], x[3 * n + 1], x[3 * n + 2]);
    }
    V += (X[1] - X[0]).dot((X[2] - X[0]).cross(X[3] - X[0])) / 6.0;
  }
  return V;
}

TEST(Solver, ZeroForceAtRestWithoutGrowth) {
  for (auto m : {test::make_single_tet(), make_box(3, 2, 2, 1.0, 0.7, 0.5)}) {
    GrowthSolver s(m, test_params(0.25));
    EXPECT_LT(max_abs(s.f()), 1e-14);
    EXPECT_EQ(s.stats().degenerate, 0);
    s.step(10);
    EXPECT_LT(max_abs(s.v()), 1e-14);
  }
}

TEST(Solver, ForcesAreMinusEnergyGradientSingleTet) {
  auto m = test::make_single_tet();
  auto p = test_params(1.0);
  p.growth.enabled = true;
  p.growth.alpha0 = 0.3;  // a grown reference state (g != 1), tangential
  p.growth.alpha1 = 0.0;
  p.growth.H0 = 1.0;
  GrowthSolver s(m, p);
  expect_forces_are_energy_gradient(s, perturbed(m.x0, 0.2, 11), 1e-7);
  EXPECT_EQ(s.stats().degenerate, 0);
  // inverted: node 3 pushed through the opposite face
  auto x = m.x0;
  x[9] = 0.4;
  x[10] = 0.3;
  x[11] = -0.25;
  s.set_state(x, std::vector<real_t>(12, 0.0), 0, 0);
  EXPECT_EQ(s.stats().inverted, 1);
  expect_forces_are_energy_gradient(s, x, 1e-7);
}

TEST(Solver, ForcesAreMinusEnergyGradientBoxBothBranches) {
  test::expect_box_forces_are_energy_gradient_both_branches(test_params(0.5));
}

TEST(Solver, RigidMotionGivesZeroForce) {
  auto m = make_box(3, 3, 2, 1.0, 1.0, 0.6);
  GrowthSolver s(m, test_params(0.3));
  const std::vector<real_t> x = test::rigidly_moved(m.x0);
  s.set_state(x, std::vector<real_t>(x.size(), 0.0), 0, 0);
  EXPECT_LT(max_abs(s.f()), 1e-13);
  EXPECT_NEAR(s.elastic_energy(), 0.0, 1e-13);
}

TEST(Solver, IsotropicGrowthRelaxesToGCubedVolumeStressFree) {
  auto m = make_box(2, 2, 2, 1.0, 1.0, 1.0);
  auto p = test_params(0.5);
  p.growth.enabled = true;
  p.growth.alpha0 = 0.2;
  p.growth.alpha1 = 0.0;
  p.growth.H0 = 1.0;
  p.growth_mode = GrowthMode::Isotropic;
  p.gamma = 0.5;
  p.dt_factor = 0.2;
  GrowthSolver s(m, p);
  const double g = s.growth_factor_per_tet()[0];
  EXPECT_NEAR(g, 1.0 + 0.2 / (1.0 + std::exp(-10.0)), 1e-14);
  s.step(4000);
  EXPECT_NEAR(total_volume(s, m), g * g * g * 1.0, 1e-9);
  EXPECT_LT(max_abs(s.f()), 1e-9);
  for (double J : s.nodal_J()) EXPECT_NEAR(J, 1.0, 1e-9);
}

TEST(Solver, TangentialGrowthOfFreeSlabKeepsThickness) {
  auto m = make_box(4, 4, 1, 1.0, 1.0, 0.25);
  for (size_t i = 0; i < m.node_normal.size(); ++i) m.node_normal[i] = (i % 3 == 2) ? 1.0 : 0.0;
  auto p = test_params(0.25);
  p.growth.enabled = true;
  p.growth.alpha0 = 0.25;
  p.growth.alpha1 = 0.0;
  p.growth.H0 = 1.0;
  p.gamma = 0.5;
  p.dt_factor = 0.2;
  GrowthSolver s(m, p);
  const double g = s.growth_factor_per_tet()[0];
  s.step(6000);
  // The relaxed slab is R G X for some rotation R (a deforming free body may turn, as a
  // falling cat does): compare rotation-invariant lengths. Grid node (i, j, k) = (k*5 + j)*5 + i.
  auto X = [&](int i, int j, int k) {
    const size_t n = static_cast<size_t>((k * 5 + j) * 5 + i);
    return Vec3(s.x()[3 * n], s.x()[3 * n + 1], s.x()[3 * n + 2]);
  };
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) {
      EXPECT_NEAR((X(i, j, 1) - X(i, j, 0)).norm(), 0.25, 1e-9) << i << "," << j;  // thickness
      if (i < 4) {
        EXPECT_NEAR((X(i + 1, j, 0) - X(i, j, 0)).norm(), 0.25 * g, 1e-9);
      }
      if (j < 4) {
        EXPECT_NEAR((X(i, j + 1, 1) - X(i, j, 1)).norm(), 0.25 * g, 1e-9);
      }
    }
  EXPECT_LT(s.elastic_energy(), 1e-14);
  EXPECT_GT(g, 1.2);
}

// Max |E_n - E_0| over t in [0, T] with E = elastic(x_n) + kinetic of (v_{n-1/2} + v_{n+1/2})/2.
double energy_drift(double dt, double T_end) {
  auto m = make_box(2, 2, 2, 1.0, 1.0, 1.0);
  auto p = test_params(0.5);
  p.dt = dt;
  GrowthSolver s(m, p);
  s.set_state(perturbed(m.x0, 0.02, 7), std::vector<real_t>(m.x0.size(), 0.0), 0, 0);
  const int n = static_cast<int>(std::lround(T_end / dt));
  double E0 = 0, drift = 0;
  const auto& vn0 = s.nodal_volume0();
  for (int k = 0; k < n; ++k) {
    const auto vold = s.v();
    const double Ee = s.elastic_energy();
    s.step(1);
    double Ek = 0;
    for (size_t i = 0; i < vold.size(); ++i) {
      const double vb = 0.5 * (vold[i] + s.v()[i]);
      Ek += 0.5 * p.rho * vn0[i / 3] * vb * vb;
    }
    if (k == 0) E0 = Ee + Ek;
    drift = std::max(drift, std::abs(Ee + Ek - E0));
  }
  EXPECT_GT(E0, 0);
  return drift / E0;
}

TEST(Solver, UndampedOscillationConservesEnergyToSecondOrder) {
  const double d1 = energy_drift(1e-3, 0.2), d2 = energy_drift(5e-4, 0.2);
  EXPECT_LT(d1, 2e-2);
  EXPECT_GT(d1 / d2, 3.0) << d1 << " " << d2;
  EXPECT_LT(d1 / d2, 5.5) << d1 << " " << d2;
}

SolverMesh graded_box() {
  auto m = make_box(6, 5, 4, 1.2, 1.0, 0.8);
  for (size_t i = 0; i < m.depth.size(); ++i) m.depth[i] = 0.8 - m.x0[3 * i + 2];
  return m;
}

SolverParams growing_params(ScatterVariant v) {
  auto p = test_params(0.2);
  p.growth.enabled = true;
  p.growth.alpha1 = 1.829;
  p.growth.H0 = 0.15;
  p.gamma = 0.5;
  p.scatter = v;
  p.block_size = 16;
  p.min_tets_per_thread = 0;  // really use every thread on this small mesh
  p.contact.enabled = true;
  return p;
}

TEST(Solver, ScatterVariantsEqualSerialAssembly) {
  const auto m = graded_box();
  auto x = perturbed(m.x0, 0.03, 21);
  x[0] += 0.2;
  x[1] += 0.2;
  x[2] += 0.2;  // a few inverted tets at the corner
  const std::vector<real_t> v(x.size(), 0.0);
  GrowthSolver ref(m, growing_params(ScatterVariant::Serial));
  ref.set_state(x, v, 0.3, 0);
  ASSERT_GT(ref.stats().inverted, 0);
  const double fmax = max_abs(ref.f());
  for (auto var : {ScatterVariant::BlockColoured, ScatterVariant::ElementColoured, ScatterVariant::Atomic,
                   ScatterVariant::ThreadBuffers}) {
    GrowthSolver s(m, growing_params(var));
    s.set_state(x, v, 0.3, 0);
    EXPECT_EQ(s.stats().inverted, ref.stats().inverted);
    EXPECT_EQ(s.stats().degenerate, ref.stats().degenerate);
    double err = 0;
    for (size_t i = 0; i < x.size(); ++i) err = std::max(err, std::abs(s.f()[i] - ref.f()[i]));
    EXPECT_LT(err, 1e-14 * fmax) << scatter_variant_name(var);
    for (size_t i = 0; i < ref.nodal_J().size(); ++i) EXPECT_NEAR(s.nodal_J()[i], ref.nodal_J()[i], 1e-14);
  }
}

TEST(Solver, NoNodeSharedByTwoBlocksOfOneColour) {
  const auto m = graded_box();
  for (auto var : {ScatterVariant::BlockColoured, ScatterVariant::ElementColoured}) {
    GrowthSolver s(m, growing_params(var));
    EXPECT_GT(s.schedule().num_blocks(), 10);
    EXPECT_GT(s.schedule().num_colours(), 1);
    EXPECT_EQ(check_schedule_colouring(s.schedule(), s.tets_in_schedule_order(), s.num_nodes()), "");
  }
  // and the check can fail: one colour holding every block
  const auto un = build_uncoloured_schedule_for_elems(static_cast<index_t>(m.tets.size() / 4), 16);
  EXPECT_NE(check_schedule_colouring(un, m.tets, static_cast<index_t>(m.x0.size() / 3)), "");
}

std::vector<real_t> run_with_threads(const SolverMesh& m, ScatterVariant var, int threads, int steps) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  GrowthSolver s(m, growing_params(var));
  s.set_state(perturbed(m.x0, 0.01, 5), std::vector<real_t>(m.x0.size(), 0.0), 0.2, 0);
  s.step(steps);
  omp_set_num_threads(saved);
  auto out = s.x();
  out.insert(out.end(), s.v().begin(), s.v().end());
  return out;
}

TEST(Solver, BitwiseIdenticalAt1And2And4Threads) {
  const auto m = graded_box();
  for (auto var : {ScatterVariant::BlockColoured, ScatterVariant::ElementColoured}) {
    const auto r1 = run_with_threads(m, var, 1, 20);
    const auto r2 = run_with_threads(m, var, 2, 20);
    const auto r4 = run_with_threads(m, var, 4, 20);
    EXPECT_EQ(std::memcmp(r1.data(), r2.data(), r1.size() * sizeof(double)), 0) << scatter_variant_name(var);
    EXPECT_EQ(std::memcmp(r1.data(), r4.data(), r1.size() * sizeof(double)), 0) << scatter_variant_name(var);
  }
}

TEST(Solver, Avx512Avx2AndBaselineKernelsGiveTheSameBits) {
  const auto m = graded_box();
  auto p = growing_params(ScatterVariant::BlockColoured);
  GrowthSolver a(m, p);
  p.allow_avx512 = false;
  GrowthSolver b(m, p);  // AVX2 when the CPU has it
  p.allow_avx2 = false;
  GrowthSolver c(m, p);
  EXPECT_STREQ(c.kernel_isa(), "baseline");
  if (std::string(a.kernel_isa()) != "avx512") GTEST_SKIP() << "CPU without AVX-512";
  EXPECT_STREQ(b.kernel_isa(), "avx2");
  const auto x = perturbed(m.x0, 0.05, 9);
  for (GrowthSolver* s : {&a, &b, &c}) {
    s->set_state(x, std::vector<real_t>(x.size(), 0.0), 0.4, 0);
    s->step(20);
  }
  EXPECT_EQ(std::memcmp(a.x().data(), c.x().data(), a.x().size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(b.x().data(), c.x().data(), b.x().size() * sizeof(double)), 0);
}

TEST(Solver, BlowUpStopsTheRunAndIsReported) {
  auto m = make_box(2, 2, 2, 1.0, 1.0, 1.0);
  auto p = test_params(0.5);
  p.dt = 0.5;  // far above the stable step
  GrowthSolver s(m, p);
  EXPECT_LT(s.stable_step().dt_cfl, p.dt);
  s.set_state(perturbed(m.x0, 0.05, 3), std::vector<real_t>(m.x0.size(), 0.0), 0, 0);
  const int done = s.step(1000);
  EXPECT_LT(done, 1000);
  EXPECT_TRUE(s.stats().nonfinite > 0 || !(s.stats().min_nodal_J > 0));
}

TEST(Solver, StableStepFromAltitudes) {
  auto m = test::make_single_tet();
  GrowthSolver s(m, test_params(1.0));
  const auto r = s.stable_step();
  // unit right tet: smallest altitude is onto the slanted face, 1/sqrt(3)
  EXPECT_NEAR(r.min_altitude, 1.0 / std::sqrt(3.0), 1e-14);
  EXPECT_EQ(r.tet, 0);
  EXPECT_NEAR(r.dt_cfl, r.min_altitude / std::sqrt((5.0 + 4.0 / 3.0 * 1.167) / 0.01), 1e-14);
  EXPECT_NEAR(s.dt(), 0.05 * 1.0 * std::sqrt(0.01 / 5.0), 1e-16);
}

}  // namespace
}  // namespace cf

namespace cf {
namespace {
using test::make_box;
TEST(Solver, MemoryEstimateMatchesStateBytes) {
  // a 16 x 16 x 16 box (24 576 tets, contact on, default block scatter); the estimate is
  // formed from the sizes alone
  auto m = make_box(16, 16, 16, 1.0, 1.0, 1.0);
  SolverParams p;
  p.a = 1.0 / 16;
  GrowthSolver s(m, p);
  const auto est = static_cast<double>(
      estimate_solver_bytes(s.num_nodes(), s.num_tets(), static_cast<index_t>(m.surf_to_node.size())));
  const auto got = static_cast<double>(s.state_bytes());
  EXPECT_GT(got, 0);
  EXPECT_NEAR(est / got, 1.0, 0.2) << "estimate " << est << " state " << got;
  // and the per-tet part: 1000 more tets at fixed nodes add 156 bytes each
  EXPECT_NEAR(static_cast<double>(estimate_solver_bytes(1000, 2000, 0) - estimate_solver_bytes(1000, 1000, 0)),
              156.0 * 1000, 156.0 * 40);
}
}  // namespace
}  // namespace cf
