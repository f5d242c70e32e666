// Pearson correlation and the centred affine fit.
#include <gtest/gtest.h>

#include <cmath>

#include "host/analysis/affine_fit.hpp"
#include "host/analysis/correlation.hpp"
#include "host/analysis/icosphere.hpp"
#include "host/core/error.hpp"

using namespace cf;
using namespace cf::analysis;

TEST(Pearson, ExactValues) {
  Eigen::VectorXd x(7);
  x << 0.3, -1.2, 4.5, 2.2, 0.0, 9.1, -3.3;
  const Eigen::VectorXd y = 2.0 * x.array() + 1.0;
  EXPECT_DOUBLE_EQ(pearson(x, y).r, 1.0);
  EXPECT_EQ(pearson(x, -x).r, -1.0);
  EXPECT_EQ(pearson(x, x).r, 1.0);
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(7, 1.0, 3.0);
  EXPECT_DOUBLE_EQ(pearson_weighted(x, y, w).r, 1.0);
  EXPECT_EQ(pearson_weighted(x, -x, w).r, -1.0);
  // Uniform weights equal the plain value.
  EXPECT_NEAR(pearson_weighted(x, x.array().square().matrix(), Eigen::VectorXd::Constant(7, 2.5)).r,
              pearson(x, x.array().square().matrix()).r, 1e-15);
}

TEST(Pearson, WeightedDiffersFromPlain) {
  Eigen::VectorXd x(4), y(4), w(4);
  x << 1, 2, 3, 4;
  y << 1, 3, 2, 4;
  w << 1, 1, 10, 1;
  const Correlation p = pearson(x, y), q = pearson_weighted(x, y, w);
  EXPECT_NEAR(p.r, 0.8, 1e-15);
  EXPECT_TRUE(q.ok);
  EXPECT_LT(q.r, p.r);
}

TEST(Pearson, ConstantIsNaNWithStatus) {
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(5, 0, 1);
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(5, 3.0);
  const Correlation r = pearson(x, c);
  EXPECT_TRUE(std::isnan(r.r));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, "CONSTANT");
  EXPECT_EQ(pearson_weighted(c, x, Eigen::VectorXd::Ones(5)).status, "CONSTANT");
  Eigen::VectorXd bad = x;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pearson(bad, x).status, "NONFINITE");
  EXPECT_EQ(pearson(x, Eigen::VectorXd::Ones(3)).status, "SIZE");
}

TEST(AffineFit, RecoversKnownMap) {
  const SurfaceMesh s = make_brainlike_surface(3);
  Eigen::Matrix3d A;
  A << 1.05, 0.02, -0.01, 0.03, 0.95, 0.04, -0.02, 0.01, 1.0 / (1.05 * 0.95);
  const Eigen::Vector3d b(0.3, -0.2, 0.1);
  for (double offset : {0.0, 1e5}) {
    MatX3r X = s.V;
    X.rowwise() += Eigen::RowVector3d::Constant(offset);
    MatX3r Y = (X * A.transpose()).rowwise() + b.transpose();
    const AffineFit fit = fit_affine(X, Y);
    // Y itself carries rounding of ~1e-16 |Y|: with the offset the recoverable accuracy of A
    // is ~1e-12 relative, and b = ybar - A xbar inherits |dA| |xbar|.
    const double tolA = offset == 0 ? 1e-13 : 1e-10;
    EXPECT_LT((fit.A - A).norm() / A.norm(), tolA) << "offset " << offset;
    const Eigen::Vector3d b_ref = b;
    EXPECT_LT((fit.b - b_ref).norm(), tolA * A.norm() * (1 + std::sqrt(3.0) * offset)) << "offset " << offset;
    EXPECT_LT(fit.rms_residual, 1e-12 * (1 + offset));
  }
}

TEST(AffineFit, DriftNorms) {
  AffineFit a, b;
  b.A(0, 0) = 1.03;
  b.A(1, 2) = -0.04;
  b.b = Eigen::Vector3d(0.0, 3.0, 4.0);
  const AffineDrift d = affine_drift(b, a);
  EXPECT_NEAR(d.frob_A, 0.05, 1e-15);
  EXPECT_NEAR(d.norm_b, 5.0, 1e-15);
  EXPECT_NEAR(d.frob_M, std::sqrt(0.05 * 0.05 + 25.0), 1e-14);
}

TEST(AffineFit, DegenerateAndMismatchedRefused) {
  MatX3r X(5, 3);
  X << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 3, 0;  // coplanar
  EXPECT_THROW(fit_affine(X, X), DataError);
  EXPECT_THROW(fit_affine(X, MatX3r(X.topRows(4))), UsageError);
}
