// Laplace-Beltrami eigenpairs against the sphere's spectrum l(l+1) with multiplicities 2l+1.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "host/analysis/eigensolver.hpp"
#include "host/analysis/icosphere.hpp"
#include "host/analysis/operators.hpp"
#include "host/core/error.hpp"

using namespace cf;
using namespace cf::analysis;

namespace {
int degree_of_index(int k) {  // sphere eigen index k -> l (l^2 <= k < (l+1)^2)
  int l = 0;
  while ((l + 1) * (l + 1) <= k) ++l;
  return l;
}
}  // namespace

class SphereSpectrum : public ::testing::TestWithParam<bool> {};

TEST_P(SphereSpectrum, Icosphere10242MatchesLTimesLPlusOne) {
  const SurfaceMesh s = make_icosphere(5);
  const SurfaceOperators op = assemble_operators(s);
  EigenOptions eo;
  // lambda_0 and the l = 1, 2, 3 multiplets (3 + 5 + 7) are k = 0..15; asking for 20 gives
  // Lanczos room to resolve all 7 copies of l = 3 (single-vector Lanczos finds repeated
  // eigenvalues only through rounding, so the multiplet at the edge of the request can lose a copy).
  eo.num_pairs = 20;
  eo.force_simplicial = GetParam();
  const EigenResult eig = laplace_beltrami_eigenpairs(op.K, op.M, s.V, eo);
  EXPECT_EQ(eig.backend, GetParam() ? "eigen-simplicial-ldlt" : "cholmod-supernodal");
  ASSERT_EQ(eig.values.size(), 20);
  EXPECT_LT(std::abs(eig.values[0]), 1e-6 * eig.values[1]);
  double max_err[4] = {0, 0, 0, 0};
  for (int k = 1; k <= 15; ++k) {
    const int l = degree_of_index(k);
    const double rel = eig.values[k] / (l * (l + 1.0)) - 1.0;
    EXPECT_LT(std::abs(rel), 2e-3) << "k=" << k;
    EXPECT_GT(rel, 0) << "Rayleigh-Ritz values lie above the exact ones, k=" << k;
    max_err[l] = std::max(max_err[l], std::abs(rel));
  }
  // analysis.md: 3.6e-4 (l=1), 7.3e-4 (l=2), 1.3e-3 (l=3) at 10 242 vertices.
  EXPECT_NEAR(max_err[1], 3.6e-4, 0.2e-4);
  EXPECT_NEAR(max_err[2], 7.3e-4, 0.2e-4);
  EXPECT_NEAR(max_err[3], 1.3e-3, 0.05e-3);
  // Multiplet boundaries: gaps between multiplets are O(1), inside them O(1e-3).
  EXPECT_GT(eig.values[4] - eig.values[3], 2.0);
  EXPECT_GT(eig.values[9] - eig.values[8], 4.0);
  EXPECT_LT(eig.values[3] - eig.values[1], 2e-3);
  EXPECT_LT(eig.values[15] - eig.values[9], 0.03);
  EXPECT_LT(eig.max_residual, 1e-8);
  EXPECT_LT(eig.orthonormality_error, 1e-10);
  EXPECT_TRUE(eig.checks_passed);
  const Eigen::MatrixXd G = eig.vectors.transpose() * (op.M * eig.vectors);
  EXPECT_LT((G - Eigen::MatrixXd::Identity(20, 20)).cwiseAbs().maxCoeff(), 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Backend, SphereSpectrum, ::testing::Values(false, true),
                         [](const auto& pinfo) { return pinfo.param ? "simplicial" : "cholmod"; });

TEST(Eigensolver, EigenvaluesScaleWithInverseSquaredLength) {
  const SurfaceMesh a = make_brainlike_surface(3);
  SurfaceMesh b = a;
  b.V = 3.0 * a.V;
  b.V.rowwise() += Eigen::RowVector3d(100, -50, 7);
  const SurfaceOperators oa = assemble_operators(a), ob = assemble_operators(b);
  EigenOptions eo;
  eo.num_pairs = 8;
  const EigenResult ea = laplace_beltrami_eigenpairs(oa.K, oa.M, a.V, eo);
  const EigenResult eb = laplace_beltrami_eigenpairs(ob.K, ob.M, b.V, eo);
  for (int k = 1; k < 8; ++k) EXPECT_NEAR(eb.values[k] * 9.0, ea.values[k], 1e-9 * ea.values[k]);
  EXPECT_NEAR(eb.centroid.x() - 3.0 * ea.centroid.x(), 100.0, 1e-9);
  // Same vertex ids: eigenvectors agree up to the 1/3 scale of M-normalisation and a sign.
  for (int k = 1; k < 8; ++k) {
    const double sgn = eb.vectors.col(k).dot(ea.vectors.col(k)) < 0 ? -1.0 : 1.0;
    EXPECT_LT((3.0 * sgn * eb.vectors.col(k) - ea.vectors.col(k)).cwiseAbs().maxCoeff(), 1e-6) << k;
  }
}

TEST(Eigensolver, ConcurrentCallsAreSerialised) {
  const SurfaceMesh s = make_ellipsoid(3, 1.0, 0.8, 0.6);
  const SurfaceOperators op = assemble_operators(s);
  EigenOptions eo;
  eo.num_pairs = 6;
  const EigenResult ref = laplace_beltrami_eigenpairs(op.K, op.M, s.V, eo);
  EigenResult r1, r2;
  std::thread t1([&] { r1 = laplace_beltrami_eigenpairs(op.K, op.M, s.V, eo); });
  std::thread t2([&] { r2 = laplace_beltrami_eigenpairs(op.K, op.M, s.V, eo); });
  t1.join();
  t2.join();
  // Deterministic start vector and one solve at a time: identical results.
  EXPECT_EQ((r1.values - ref.values).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((r2.values - ref.values).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Eigensolver, BadOptionsRefused) {
  const SurfaceMesh s = make_icosphere(1);
  const SurfaceOperators op = assemble_operators(s);
  EigenOptions eo;
  eo.sigma = 0.0;
  EXPECT_THROW(laplace_beltrami_eigenpairs(op.K, op.M, s.V, eo), UsageError);
  eo.sigma = -0.01;
  eo.num_pairs = 100;
  EXPECT_THROW(laplace_beltrami_eigenpairs(op.K, op.M, s.V, eo), UsageError);
}
