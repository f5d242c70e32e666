// The compressible Mooney-Rivlin law (kernels/mooney_rivlin.hpp): P = dW/dF in both branches,
// zero stress at rest and under rotation, continuity across the branch switch, the
// neo-Hookean limit beta = 0, the small-strain shear modulus; and in the solver: element forces
// = -dE/dx in both branches, zero force under a rigid motion, same bits on every ISA.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <random>

#include "fixtures.hpp"
#include "kernels/laws.hpp"
#include "kernels/solver.hpp"

namespace cf {
namespace {
using test::fd_stress;
using test::perturbed;
using test::random_rotation;

using test::make_box;
using test::max_abs;
using test::test_params;

const MooneyRivlin kLaw{5.0, 0.1, 0.6};

TEST(MooneyRivlin, StressIsEnergyGradientRegularBranch) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  int tested = 0;
  for (int it = 0; it < 50; ++it) {
    Mat3 F = Mat3::Identity();
    for (int i = 0; i < 9; ++i) F(i / 3, i % 3) += U(rng);
    if (!nh_regular_branch(F, kLaw.eps)) continue;
    const real_t mu = 1.0 + 0.2 * it / 50.0;
    bool inv = true;
    const Mat3 P = kLaw.stress(F, mu, F.determinant(), &inv);
    EXPECT_FALSE(inv);
    const Mat3 Pfd = fd_stress(kLaw, F, mu, 1e-6);
    EXPECT_LT((P - Pfd).norm(), 1e-7 * (1 + P.norm())) << "F=\n" << F;
    ++tested;
  }
  EXPECT_GT(tested, 40);
}

TEST(MooneyRivlin, StressIsEnergyGradientInvertedBranch) {
  int tested = 0;
  test::expect_stress_is_energy_gradient_inverted_branch(kLaw, &tested);
  EXPECT_GT(tested, 30);
}

TEST(MooneyRivlin, ZeroStressAtRestAndUnderRotation) {
  EXPECT_LT(kLaw.stress(Mat3::Identity(), 1.0, 1.0).norm(), 1e-15);
  EXPECT_NEAR(kLaw.energy(Mat3::Identity(), 1.0), 0.0, 1e-15);
  std::mt19937 rng(3);
  for (int it = 0; it < 20; ++it) {
    const Mat3 R = random_rotation(rng);
    EXPECT_LT(kLaw.stress(R, 1.0, 1.0).norm(), 1e-14);
    EXPECT_NEAR(kLaw.energy(R, 1.0), 0.0, 1e-14);
  }
}

TEST(MooneyRivlin, BranchesAgreeAtTheSwitch) { test::expect_branches_agree_at_the_switch(kLaw); }

TEST(MooneyRivlin, BetaZeroIsNeoHookean) {
  const MooneyRivlin mr{5.0, 0.1, 0.0};
  const NeoHookean nh{5.0, 0.1};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  for (int it = 0; it < 20; ++it) {
    Mat3 F = Mat3::Identity();
    for (int i = 0; i < 9; ++i) F(i / 3, i % 3) += U(rng);
    if (!(F.determinant() > 0.2)) continue;
    EXPECT_LT((mr.stress(F, 1.3, 0.95) - nh.stress(F, 1.3, 0.95)).norm(), 1e-13);
    EXPECT_NEAR(mr.energy(F, 1.3), nh.energy(F, 1.3), 1e-13);
  }
  // and the inverted branch
  const Mat3 F = random_rotation(rng) * Vec3(-0.2, 0.7, 1.5).asDiagonal() * random_rotation(rng).transpose();
  EXPECT_LT((mr.stress(F, 1.3, 0.95) - nh.stress(F, 1.3, 0.95)).norm(), 1e-12);
  EXPECT_NEAR(mr.energy(F, 1.3), nh.energy(F, 1.3), 1e-12);
}

TEST(MooneyRivlin, SmallStrainShearModulusIsMuForEveryBeta) {
  // simple shear F = I + gamma e1 e2^T: P_01 = mu gamma + O(gamma^3), whatever beta
  const real_t gamma = 1e-4, mu = 1.7;
  Mat3 F = Mat3::Identity();
  F(0, 1) = gamma;
  for (real_t beta : {0.0, 0.3, 1.0}) {
    const MooneyRivlin law{5.0, 0.1, beta};
    EXPECT_NEAR(law.stress(F, mu, 1.0)(0, 1) / gamma, mu, 1e-6) << beta;
  }
  // at finite shear the second invariant stiffens differently: beta matters
  F(0, 1) = 0.8;
  EXPECT_GT(std::abs(MooneyRivlin{5.0, 0.1, 1.0}.stress(F, mu, 1.0)(0, 0) -
                     MooneyRivlin{5.0, 0.1, 0.0}.stress(F, mu, 1.0)(0, 0)),
            0.1);
}

// ---- the law in the solver

SolverParams mr_params(double a) {
  auto p = test_params(a);
  p.law.kind = MaterialLaw::MooneyRivlin;
  p.law.mr_beta = 0.6;
  return p;
}

TEST(MooneyRivlinSolver, ForcesAreMinusEnergyGradientBothBranches) {
  // deformed states: the comparisons are not 0 = 0
  for (double max_f : test::expect_box_forces_are_energy_gradient_both_branches(mr_params(0.5))) EXPECT_GT(max_f, 1e-3);
}

TEST(MooneyRivlinSolver, RigidMotionGivesZeroForce) {
  auto m = make_box(3, 3, 2, 1.0, 1.0, 0.6);
  GrowthSolver s(m, mr_params(0.3));
  std::vector<real_t> x = test::rigidly_moved(m.x0);
  s.set_state(x, std::vector<real_t>(x.size(), 0.0), 0, 0);
  EXPECT_LT(max_abs(s.f()), 1e-13);
  EXPECT_NEAR(s.elastic_energy(), 0.0, 1e-13);
  // and the check can fail: the same motion plus a shear has forces
  for (size_t i = 0; i < x.size() / 3; ++i) x[3 * i] += 0.2 * m.x0[3 * i + 2];
  s.set_state(x, std::vector<real_t>(x.size(), 0.0), 0, 0);
  EXPECT_GT(max_abs(s.f()), 1e-3);
}

TEST(MooneyRivlinSolver, LawChangesTheForcesAndEveryIsaGivesTheSameBits) {
  auto m = make_box(4, 3, 3, 1.0, 0.8, 0.6);
  auto p = mr_params(0.25);
  p.growth.enabled = true;
  p.growth.alpha1 = 1.829;
  p.growth.H0 = 0.2;
  for (size_t i = 0; i < m.depth.size(); ++i) m.depth[i] = 0.6 - m.x0[3 * i + 2];
  const auto x = perturbed(m.x0, 0.04, 9);
  const std::vector<real_t> v(x.size(), 0.0);
  GrowthSolver a(m, p);
  p.allow_avx512 = false;
  GrowthSolver b(m, p);
  p.allow_avx2 = false;
  GrowthSolver c(m, p);
  EXPECT_STREQ(c.kernel_isa(), "baseline");
  for (GrowthSolver* s : {&a, &b, &c}) {
    s->set_state(x, v, 0.4, 0);
    s->step(10);
  }
  EXPECT_EQ(std::memcmp(a.x().data(), c.x().data(), a.x().size() * sizeof(double)), 0) << a.kernel_isa();
  EXPECT_EQ(std::memcmp(b.x().data(), c.x().data(), b.x().size() * sizeof(double)), 0) << b.kernel_isa();
  p.law.kind = MaterialLaw::NeoHookean;
  GrowthSolver nh(m, p);
  nh.set_state(x, v, 0.4, 0);
  nh.step(10);
  double diff = 0;
  for (size_t i = 0; i < x.size(); ++i) diff = std::max(diff, std::abs(nh.x()[i] - c.x()[i]));
  EXPECT_GT(diff, 1e-9);
}

TEST(MooneyRivlinSolver, BetaOutsideZeroOneIsRefused) {
  auto p = mr_params(0.5);
  p.law.mr_beta = 1.5;
  EXPECT_THROW(GrowthSolver(test::make_single_tet(), p), std::invalid_argument);
}

}  // namespace
}  // namespace cf
