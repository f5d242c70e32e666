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
using test::random_rotation;

Mat3 fd_stress(const NeoHookean& law, const Mat3& F, real_t mu, real_t h) {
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
  const NeoHookean law{5.0, 0.1};
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> S(0.3, 1.6), S1(-0.6, 0.09);
  for (int it = 0; it < 50; ++it) {
    // F = U diag(s1, s2, s3) V^T with s1 < eps (possibly negative: inverted), distinct values
    const Vec3 s(S1(rng), S(rng), S(rng));
    if (std::abs(s(1) - s(2)) < 0.05 || std::abs(s(0)) < 1e-3) continue;
    const Mat3 F = random_rotation(rng) * s.asDiagonal() * random_rotation(rng).transpose();
    ASSERT_FALSE(nh_regular_branch(F, law.eps));
    bool inv = false;
    const Mat3 P = law.stress(F, 1.1, F.determinant(), &inv);
    EXPECT_TRUE(inv);
    const Mat3 Pfd = fd_stress(law, F, 1.1, 1e-6);
    EXPECT_LT((P - Pfd).norm(), 1e-6 * (1 + P.norm())) << "s = " << s.transpose();
  }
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

TEST(NeoHookean, BranchesAgreeAtTheSwitch) {
  const NeoHookean law{5.0, 0.1};
  std::mt19937 rng(4);
  const Mat3 U = random_rotation(rng), V = random_rotation(rng);
  const Mat3 Fa = U * Vec3(0.1 * (1 + 1e-12), 0.8, 1.3).asDiagonal() * V.transpose();
  const Mat3 Fb = U * Vec3(0.1 * (1 - 1e-12), 0.8, 1.3).asDiagonal() * V.transpose();
  ASSERT_TRUE(nh_regular_branch(Fa, law.eps));
  ASSERT_FALSE(nh_regular_branch(Fb, law.eps));
  EXPECT_LT((law.stress(Fa, 1.0, 0.9) - law.stress(Fb, 1.0, 0.9)).norm(), 1e-7);
  EXPECT_NEAR(law.energy(Fa, 1.0), law.energy(Fb, 1.0), 1e-10);
}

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
