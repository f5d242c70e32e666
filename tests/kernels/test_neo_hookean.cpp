// Constitutive law: P = dW/dF in both branches, zero stress at rest and under rotation,
// continuity across the branch switch, the vectorised helpers.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "fixtures.hpp"
#include "kernels/fast_math.hpp"
#include "kernels/neo_hookean.hpp"

namespace cf {
namespace {
using test::fd_stress;
using test::random_rotation;

TEST(NeoHookean, StressIsEnergyGradientRegularBranch) {
  const NeoHookean law{5.0, 0.1};
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  int tested = 0;
  for (int it = 0; it < 50; ++it) {
    Mat3 F = Mat3::Identity();
    for (int i = 0; i < 9; ++i) F(i / 3, i % 3) += U(rng);
    if (!nh_regular_branch(F, law.eps)) continue;
    const real_t mu = 1.0 + 0.2 * it / 50.0;
    const Mat3 P = law.stress(F, mu, F.determinant());
    const Mat3 Pfd = fd_stress(law, F, mu, 1e-6);
    EXPECT_LT((P - Pfd).norm(), 1e-7 * (1 + P.norm())) << "F=\n" << F;
    ++tested;
  }
  EXPECT_GT(tested, 40);
}

TEST(NeoHookean, StressIsEnergyGradientInvertedBranch) {
  int tested = 0;
  test::expect_stress_is_energy_gradient_inverted_branch(NeoHookean{5.0, 0.1}, &tested);
}

TEST(NeoHookean, ZeroStressAtRestAndUnderRotation) {
  const NeoHookean law{5.0, 0.1};
  EXPECT_LT(law.stress(Mat3::Identity(), 1.0, 1.0).norm(), 1e-15);
  std::mt19937 rng(3);
  for (int it = 0; it < 20; ++it) {
    const Mat3 R = random_rotation(rng);
    EXPECT_LT(law.stress(R, 1.0, 1.0).norm(), 1e-14);
    EXPECT_NEAR(law.energy(R, 1.0), 0.0, 1e-14);
  }
}

TEST(NeoHookean, BranchesAgreeAtTheSwitch) { test::expect_branches_agree_at_the_switch(NeoHookean{5.0, 0.1}); }

TEST(NeoHookean, SignedSvdHasRotationsAndNegativeSmallestForInverted) {
  std::mt19937 rng(5);
  const Mat3 F = random_rotation(rng) * Vec3(-0.2, 0.7, 1.5).asDiagonal() * random_rotation(rng).transpose();
  Mat3 U, V;
  Vec3 s;
  signed_svd(F, U, s, V);
  EXPECT_NEAR(U.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(V.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(s(0), -0.2, 1e-12);
  EXPECT_LT((U * s.asDiagonal() * V.transpose() - F).norm(), 1e-12);
}

TEST(NeoHookean, RegularBranchTestMatchesSmallestSingularValue) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int it = 0; it < 2000; ++it) {
    Mat3 F;
    for (int i = 0; i < 9; ++i) F(i / 3, i % 3) = U(rng);
    Eigen::JacobiSVD<Mat3> svd(F);
    const bool expect = svd.singularValues()(2) > 0.1 && F.determinant() > 0;
    if (std::abs(svd.singularValues()(2) - 0.1) < 1e-9) continue;
    EXPECT_EQ(nh_regular_branch(F, 0.1), expect) << F;
  }
}

TEST(FastMath, ExpAndInverseCubeRootAreAccurate) {
  double me = 0, mc = 0;
  for (double x = -60; x < 60; x += 0.0137) me = std::max(me, std::abs(exp_vec(x) - std::exp(x)) / std::exp(x));
  for (double x = 1e-6; x < 1e6; x *= 1.0137) mc = std::max(mc, std::abs(inv_cbrt_vec(x) * std::cbrt(x) - 1.0));
  EXPECT_LT(me, 2e-15);
  EXPECT_LT(mc, 2e-15);
  EXPECT_EQ(exp_vec(0.0), 1.0);
  EXPECT_EQ(inv_cbrt_vec(8.0), 0.5);
}

}  // namespace
}  // namespace cf
