// The whole pipeline on synthetic surfaces.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>

#include "host/analysis/compare.hpp"
#include "host/analysis/icosphere.hpp"
#include "host/analysis/smoothing.hpp"
#include "host/core/error.hpp"

using namespace cf;
using namespace cf::analysis;

TEST(Compare, SurfaceAgainstItselfCorrelatesOne) {
  const SurfaceMesh s = make_brainlike_surface(4);
  const CompareResult r = compare_surfaces(s, s);
  ASSERT_EQ(r.status, "OK");
  EXPECT_NEAR(r.r_ab.r, 1.0, 1e-12);
  EXPECT_NEAR(r.r_ba.r, 1.0, 1e-12);
  EXPECT_NEAR(r.r_ab_weighted.r, 1.0, 1e-12);
  EXPECT_EQ(r.stats_ab.fallbacks(), 0);
  EXPECT_EQ(r.a.selection.index, r.b.selection.index);
  EXPECT_TRUE(r.a.quality.bijective);
  EXPECT_NEAR(r.smooth_time, default_smoothing_time(r.a.check.area), 1e-15);
  EXPECT_GT(r.a.shape.hull_area, 0.0);
  EXPECT_EQ(r.a.eig.values.size(), 10);
}

TEST(Compare, ResolutionAndAffineChangesKeepHighCorrelation) {
  const SurfaceMesh fine = make_brainlike_surface(5), coarse = make_brainlike_surface(4);
  CompareOptions opt;
  opt.texture = TextureKind::A2;
  const CompareResult r = compare_surfaces(fine, coarse, opt);
  ASSERT_EQ(r.status, "OK");
  EXPECT_GT(r.r_ab.r, 0.95);
  EXPECT_GT(r.r_ba.r, 0.95);
  EXPECT_NE(r.r_ab.r, r.r_ba.r);  // the two directions differ slightly
  // Area-preserving stretches diag(1+e, 1-e, 1/((1+e)(1-e))): the same mesh, so the same
  // eigenfunction choice; the correlation falls as the eigenfunctions stop being (whitened)
  // linear coordinates (measured with A2 on this surface: e = 0.01 -> 0.976, 0.05 -> 0.648).
  double prev = 1.0;
  for (double e : {0.01, 0.05}) {
    SurfaceMesh deformed = coarse;
    const Eigen::Vector3d d(1 + e, 1 - e, 1.0 / ((1 + e) * (1 - e)));
    deformed.V = coarse.V * d.asDiagonal();
    const CompareResult q = compare_surfaces(coarse, deformed, opt);
    ASSERT_EQ(q.status, "OK");
    EXPECT_EQ(q.a.selection.index, q.b.selection.index);
    if (e == 0.01) {
      EXPECT_GT(q.r_ab.r, 0.95);
    }
    EXPECT_LT(q.r_ab.r, prev);
    prev = q.r_ab.r;
  }
}

TEST(Compare, TexturesAndMassOptions) {
  const SurfaceMesh s = make_brainlike_surface(4);
  const SurfaceMesh t = make_brainlike_surface(4, 0.05, 9.0);
  for (TextureKind tex : {TextureKind::A1, TextureKind::A1Curvature, TextureKind::A2})
    for (MassKind m : {MassKind::Consistent, MassKind::Lumped}) {
      CompareOptions opt;
      opt.texture = tex;
      opt.mass = m;
      opt.global_shape = false;
      const CompareResult r = compare_surfaces(s, t, opt);
      ASSERT_EQ(r.status, "OK") << to_string(tex) << " " << to_string(m);
      EXPECT_GT(r.r_ab.r, 0.9) << to_string(tex) << " " << to_string(m);
    }
}

TEST(Compare, BadInputRefusedNamingTheSurface) {
  SurfaceMesh s = make_icosphere(2);
  s.F.col(1).swap(s.F.col(2));
  s.source = "inverted.off";
  try {
    compare_surfaces(make_icosphere(2), s);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "inverted-surface");
    EXPECT_NE(std::string(e.what()).find("inverted.off"), std::string::npos);
  }
}

// The smoothing and eigen chains run side by side (2 threads) or one after the other
// (1 thread, or overlap off): every output bit must be the same.
TEST(Compare, SideBySideChainsGiveTheSameBitsAsSequential) {
  const SurfaceMesh s = make_brainlike_surface(4);
  CompareOptions seq;
  seq.overlap_chains = false;
  CompareOptions par;
  ASSERT_GE(omp_get_max_threads(), 2) << "run with OMP_NUM_THREADS >= 2";
  const real_t T = default_smoothing_time(4 * M_PI);
  const SurfaceAnalysis a = analyze_surface(s, seq, T), b = analyze_surface(s, par, T);
  EXPECT_FALSE(a.times.overlapped);
  EXPECT_TRUE(b.times.overlapped);
  auto same = [](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
    return x.rows() == y.rows() && x.cols() == y.cols() &&
           std::memcmp(x.data(), y.data(), sizeof(double) * static_cast<size_t>(x.size())) == 0;
  };
  EXPECT_TRUE(same(a.texture, b.texture));
  EXPECT_TRUE(same(a.eig.values, b.eig.values));
  EXPECT_TRUE(same(a.eig.vectors, b.eig.vectors));
  EXPECT_TRUE(same(a.sphere, b.sphere));
  EXPECT_EQ(a.shape.hull_area, b.shape.hull_area);
  EXPECT_EQ(a.status, b.status);
}
