// Central-projection resampling between spherical meshes.
#include <gtest/gtest.h>

#include <cmath>

#include "host/analysis/correlation.hpp"
#include "host/analysis/icosphere.hpp"
#include "host/analysis/resample.hpp"
#include "host/core/error.hpp"

using namespace cf;
using namespace cf::analysis;

namespace {
Eigen::VectorXd smooth_function(const MatX3r& P) {
  Eigen::VectorXd f(P.rows());
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    f[i] = std::sin(3 * P(i, 0)) * std::cos(2 * P(i, 1)) + P(i, 2) * P(i, 2) + 0.5 * P(i, 0) * P(i, 1);
  return f;
}
}  // namespace

TEST(Resample, IdentityReproducesValues) {
  const SurfaceMesh s = make_icosphere(5);
  const Eigen::VectorXd f = smooth_function(s.V);
  ResampleStats st;
  const Eigen::VectorXd g = resample_on_sphere(s.V, s.F, f, s.V, &st);
  EXPECT_LT((g - f).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(pearson(f, g).r, 1.0);
  EXPECT_EQ(st.queries, s.num_vertices());
  EXPECT_EQ(st.fallbacks(), 0);
}

TEST(Resample, LinearFunctionsAreExactInsideTriangles) {
  // Barycentric interpolation of a function linear on each flat triangle: resampling the
  // icosphere's own linear data at face centroids reproduces the centroid average.
  const SurfaceMesh s = make_icosphere(3);
  const Eigen::VectorXd f = smooth_function(s.V);
  MatX3r Q(s.F.rows(), 3);
  Eigen::VectorXd expect(s.F.rows());
  for (Eigen::Index t = 0; t < s.F.rows(); ++t) {
    Q.row(t) = (s.V.row(s.F(t, 0)) + s.V.row(s.F(t, 1)) + s.V.row(s.F(t, 2))) / 3.0;
    expect[t] = (f[s.F(t, 0)] + f[s.F(t, 1)] + f[s.F(t, 2)]) / 3.0;
  }
  ResampleStats st;
  const Eigen::VectorXd g = resample_on_sphere(s.V, s.F, f, Q, &st);
  EXPECT_LT((g - expect).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_EQ(st.fallbacks(), 0);
}

TEST(Resample, SmoothFunction40kTo10k) {
  const SurfaceMesh src = make_icosphere(6), dst = make_icosphere(5);
  ResampleStats st;
  const Eigen::VectorXd g = resample_on_sphere(src.V, src.F, smooth_function(src.V), dst.V, &st);
  const Correlation r = pearson(g, smooth_function(dst.V));
  EXPECT_GT(r.r, 0.99999);
  EXPECT_EQ(st.fallbacks(), 0);
  // And 10k -> 40k (queries mostly inside triangles, not at vertices).
  const Eigen::VectorXd h = resample_on_sphere(dst.V, dst.F, smooth_function(dst.V), src.V, &st);
  EXPECT_GT(pearson(h, smooth_function(src.V)).r, 0.9999);
  EXPECT_EQ(st.fallbacks(), 0);
}

TEST(Resample, NonUniformMapNeedsNoFallbackWithK8) {
  // A strongly non-uniform map of the sphere onto itself: points pulled towards +z.
  SurfaceMesh s = make_icosphere(5);
  for (Eigen::Index i = 0; i < s.V.rows(); ++i) {
    Eigen::Vector3d p = s.V.row(i);
    p.z() = std::tanh(2.0 * p.z() + 1.0);
    s.V.row(i) = p.normalized().transpose();
  }
  const SurfaceMesh q = make_icosphere(4);
  ResampleStats st;
  resample_on_sphere(s.V, s.F, smooth_function(s.V), q.V, &st);
  EXPECT_EQ(st.fallbacks(), 0);
  ResampleOptions k1;
  k1.k = 1;
  ResampleStats st1;
  resample_on_sphere(s.V, s.F, smooth_function(s.V), q.V, &st1, k1);
  EXPECT_GT(st1.walked, 0);  // with one candidate many queries miss and walk
  EXPECT_EQ(st1.clamped, 0);
}
