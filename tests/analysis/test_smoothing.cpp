// Heat smoothing invariants: conservation of 1^T M u, decreasing M-variance, exact decay of
// eigenvectors by (1 + dtau lambda)^-N.
#include <gtest/gtest.h>

#include <cmath>

#include "host/analysis/eigensolver.hpp"
#include "host/analysis/icosphere.hpp"
#include "host/analysis/operators.hpp"
#include "host/analysis/smoothing.hpp"
#include "host/analysis/sparse_cholesky.hpp"
#include "host/analysis/textures.hpp"
#include "host/core/error.hpp"

using namespace cf;
using namespace cf::analysis;

namespace {
double m_variance(const SparseMatrix& M, const Eigen::VectorXd& u) {
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(u.size());
  const double W = one.dot(M * one);
  const double mean = one.dot(M * u) / W;
  const Eigen::VectorXd d = u.array() - mean;
  return d.dot(M * d) / W;
}
}  // namespace

class SmoothingMass : public ::testing::TestWithParam<bool> {};

TEST_P(SmoothingMass, ConservesMassAndDecreasesVariance) {
  const bool lumped = GetParam();
  const SurfaceMesh s = make_brainlike_surface(4);
  const SurfaceOperators op = assemble_operators(s);
  const SparseMatrix M = lumped ? diagonal_matrix(op.ML) : op.M;
  const Eigen::VectorXd u = mean_curvature_cotangent(s, op, vertex_normals_area_weighted(s));
  SmoothingOptions so;
  so.total_time = default_smoothing_time(op.total_area);
  so.steps = 10;
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(u.size());
  double prev_var = m_variance(M, u);
  Eigen::VectorXd v = u;
  SmoothingOptions one_step = so;
  one_step.total_time = so.total_time / so.steps;
  one_step.steps = 1;
  for (int k = 0; k < so.steps; ++k) {
    v = heat_smooth(op.K, M, v, one_step);
    const double var = m_variance(M, v);
    EXPECT_LT(var, prev_var) << "step " << k;
    prev_var = var;
  }
  const double m0 = one.dot(M * u), m1 = one.dot(M * v);
  EXPECT_NEAR(m1, m0, 1e-12 * std::abs(m0));
  // The plain mean is not conserved (the mesh is non-uniform).
  EXPECT_GT(std::abs(v.mean() - u.mean()), 1e-8);
  // Ten 1-step calls equal one 10-step call.
  const Eigen::VectorXd w = heat_smooth(op.K, M, u, so);
  EXPECT_LT((w - v).cwiseAbs().maxCoeff(), 1e-12 * u.cwiseAbs().maxCoeff());
}

INSTANTIATE_TEST_SUITE_P(Mass, SmoothingMass, ::testing::Values(false, true),
                         [](const auto& pinfo) { return pinfo.param ? "lumped" : "consistent"; });

TEST(Smoothing, EigenvectorDecaysExactly) {
  const SurfaceMesh s = make_ellipsoid(4, 1.0, 0.8, 0.6);
  const SurfaceOperators op = assemble_operators(s);
  EigenOptions eo;
  eo.num_pairs = 6;
  const EigenResult eig = laplace_beltrami_eigenpairs(op.K, op.M, s.V, eo);
  ASSERT_TRUE(eig.checks_passed);
  SmoothingOptions so;
  so.total_time = 0.05;
  so.steps = 10;
  const double dtau = so.total_time / so.steps;
  for (int k : {1, 3, 5}) {
    const Eigen::VectorXd phi = eig.vectors.col(k);
    const Eigen::VectorXd out = heat_smooth(op.K, op.M, phi, so);
    const double factor = std::pow(1.0 + dtau * eig.values[k], -so.steps);
    EXPECT_LT((out - factor * phi).cwiseAbs().maxCoeff(), 1e-9 * phi.cwiseAbs().maxCoeff()) << "k=" << k;
  }
}

TEST(Smoothing, ZeroTimeIsIdentityAndBadOptionsRefused) {
  const SurfaceMesh s = make_icosphere(2);
  const SurfaceOperators op = assemble_operators(s);
  const Eigen::VectorXd u = s.V.col(2);
  SmoothingOptions so;
  so.total_time = 0;
  EXPECT_EQ((heat_smooth(op.K, op.M, u, so) - u).cwiseAbs().maxCoeff(), 0.0);
  so.total_time = -1;
  EXPECT_THROW(heat_smooth(op.K, op.M, u, so), UsageError);
  so.total_time = 1;
  so.steps = 0;
  EXPECT_THROW(heat_smooth(op.K, op.M, u, so), UsageError);
}

TEST(SparseCholesky, ReusesTheSymbolicAnalysisForTheSamePattern) {
  const SurfaceMesh s = make_brainlike_surface(3);
  const SurfaceOperators op = assemble_operators(s);
  for (bool simplicial : {false, true}) {
    SparseCholesky chol;
    const SparseMatrix A1 = op.M + 0.01 * op.K, A2 = op.K + 0.5 * op.M;
    const Eigen::VectorXd b = s.V.col(0);
    chol.factor(A1, "A1", simplicial);
    const Eigen::VectorXd x1 = chol.solve(b);
    chol.factor(A2, "A2", simplicial);
    const Eigen::VectorXd x2 = chol.solve(b);
    EXPECT_EQ(chol.analyses(), 1);
    EXPECT_LT((A1 * x1 - b).norm(), 1e-12 * b.norm());
    EXPECT_LT((A2 * x2 - b).norm(), 1e-12 * b.norm());
    // A different pattern (lumped mass: diagonal only) is analysed afresh.
    const SparseMatrix A3 = diagonal_matrix(op.ML);
    chol.factor(A3, "A3", simplicial);
    EXPECT_EQ(chol.analyses(), 2);
    EXPECT_LT((A3 * chol.solve(b) - b).norm(), 1e-12 * b.norm());
  }
}
