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
using test::perturbed;
using test::random_rotation;

using test::make_box;
using test::max_abs;
using test::test_params;

const MooneyRivlin kLaw{5.0, 0.1, 0.6};

Mat3 fd_stress(const MooneyRivlin& law, const Mat3& F, real_t mu, real_t h) {
  Mat3 P;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      Mat3 Fp = F, Fm = F;
      Fp(r, c) += h;
      Fm(r, c) -= h;
      P(r, c) = (law.energy(Fp, mu) - law.energy(Fm, mu)) / (2 * h);
    }
  return P;
}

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
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> S(0.3, 1.6), S1(-0.6, 0.09);
  int tested = 0;
  for (int it = 0; it < 50; ++it) {
    const Vec3 s(S1(rng), S(rng), S(rng));
    if (std::abs(s(1) - s(2)) < 0.05 || std::abs(s(0)) < 1e-3) continue;
    const Mat3 F = random_rotation(rng) * s.asDiagonal() * random_rotation(rng).transpose();
    ASSERT_FALSE(nh_regular_branch(F, kLaw.eps));
    bool inv = false;
    const Mat3 P = kLaw.stress(F, 1.1, F.determinant(), &inv);
    EXPECT_TRUE(inv);
    const Mat3 Pfd = fd_stress(kLaw, F, 1.1, 1e-6);
    EXPECT_LT((P - Pfd).norm(), 1e-6 * (1 + P.norm())) << "s = " << s.transpose();
    ++tested;
  }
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

TEST(MooneyRivlin, BranchesAgreeAtTheSwitch) {
  std::mt19937 rng(4);
  const Mat3 U = random_rotation(rng), V = random_rotation(rng);
  const Mat3 Fa = U * Vec3(0.1 * (1 + 1e-12), 0.8, 1.3).asDiagonal() * V.transpose();
  const Mat3 Fb = U * Vec3(0.1 * (1 - 1e-12), 0.8, 1.3).asDiagonal() * V.transpose();
  ASSERT_TRUE(nh_regular_branch(Fa, kLaw.eps));
  ASSERT_FALSE(nh_regular_branch(Fb, kLaw.eps));
  EXPECT_LT((kLaw.stress(Fa, 1.0, 0.9) - kLaw.stress(Fb, 1.0, 0.9)).norm(), 1e-7);
  EXPECT_NEAR(kLaw.energy(Fa, 1.0), kLaw.energy(Fb, 1.0), 1e-10);
}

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

// f = -dE/dx by central differences of elastic_energy() over every coordinate.
void expect_law_forces_are_energy_gradient(GrowthSolver& s, const std::vector<real_t>& x, double tol) {
  const std::vector<real_t> v0(x.size(), 0.0);
  s.set_state(x, v0, s.time(), 0);
  const std::vector<real_t> f = s.f();
  const double h = 1e-6;
  double err = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    auto xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    s.set_state(xp, v0, s.time(), 0);
    const double Ep = s.elastic_energy();
    s.set_state(xm, v0, s.time(), 0);
    const double Em = s.elastic_energy();
    err = std::max(err, std::abs(-(Ep - Em) / (2 * h) - f[i]));
  }
  EXPECT_GT(max_abs(f), 1e-3);  // a deformed state: the comparison is not 0 = 0
  EXPECT_LT(err, tol * (1 + max_abs(f))) << "max |f| = " << max_abs(f);
  s.set_state(x, v0, s.time(), 0);
}

TEST(MooneyRivlinSolver, ForcesAreMinusEnergyGradientBothBranches) {
  auto m = make_box(2, 2, 1, 1.0, 1.0, 0.5);
  for (size_t i = 0; i < m.depth.size(); ++i) m.depth[i] = 0.5 - m.x0[3 * i + 2];  // cortex at the top
  auto p = mr_params(0.5);
  p.growth.enabled = true;
  p.growth.alpha0 = 0.4;
  p.growth.alpha1 = 0.0;
  p.growth.H0 = 0.25;
  GrowthSolver s(m, p);
  const auto x = perturbed(m.x0, 0.08, 12);
  expect_law_forces_are_energy_gradient(s, x, 1e-7);
  EXPECT_EQ(s.stats().degenerate, 0);
  auto xi = x;
  xi[0] += 0.75;
  xi[1] += 0.75;
  xi[2] += 0.75;  // node 0 past the cell's far corner: inverted
  s.set_state(xi, std::vector<real_t>(xi.size(), 0.0), 0, 0);
  EXPECT_GT(s.stats().inverted, 0);
  expect_law_forces_are_energy_gradient(s, xi, 1e-7);
}

TEST(MooneyRivlinSolver, RigidMotionGivesZeroForce) {
  auto m = make_box(3, 3, 2, 1.0, 1.0, 0.6);
  GrowthSolver s(m, mr_params(0.3));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, -0.5).normalized()).toRotationMatrix();
  const Vec3 tr(0.3, -1.2, 2.0);
  std::vector<real_t> x(m.x0.size());
  for (size_t i = 0; i < x.size() / 3; ++i) {
    const Vec3 y = R * Vec3(m.x0[3 * i], m.x0[3 * i + 1], m.x0[3 * i + 2]) + tr;
    for (int d = 0; d < 3; ++d) x[3 * i + d] = y(d);
  }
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
