// End-to-end comparisons on the real shared surfaces (skip when ../shared is absent).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "host/analysis/affine_fit.hpp"
#include "host/analysis/compare.hpp"
#include "host/analysis/smoothing.hpp"
#include "host/core/error.hpp"
#include "host/io/surface_io.hpp"
#include "testutil.hpp"

using namespace cf;
using namespace cf::analysis;

namespace {
void report(const char* name, const SurfaceAnalysis& a) {
  std::cout << name << ": status " << a.status << ", nodal domains u1..u6:";
  for (index_t c : a.selection.nodal_count) std::cout << ' ' << c;
  std::cout << ", selection (x, y, z) = (u" << a.selection.index[0] << ", u" << a.selection.index[1] << ", u"
            << a.selection.index[2] << "), corr " << a.selection.corr[0] << ' ' << a.selection.corr[1] << ' '
            << a.selection.corr[2] << ", flipped " << a.quality.flipped << ", degree " << a.quality.degree << ", GI "
            << a.shape.gyrification_index << "\n";
}
}  // namespace

TEST(RealSurfaces, FerretAgainstItself) {
  CF_REQUIRE_SHARED(path, "ferret_P0_smooth.off");
  const SurfaceMesh s = read_surface(path);
  ASSERT_EQ(s.num_vertices(), 27403);
  const CompareResult r = compare_surfaces(s, s);
  report("ferret", r.a);
  ASSERT_EQ(r.status, "OK");
  EXPECT_NEAR(r.r_ab.r, 1.0, 1e-12);
  EXPECT_NEAR(r.r_ba.r, 1.0, 1e-12);
  EXPECT_NEAR(r.r_ab_weighted.r, 1.0, 1e-12);
  EXPECT_EQ(r.stats_ab.fallbacks(), 0);
  EXPECT_TRUE(r.a.eig.checks_passed);
  EXPECT_TRUE(r.a.quality.bijective);
  EXPECT_GT(r.a.shape.gyrification_index, 1.0);
}

TEST(RealSurfaces, FerretAgainstAreaPreservingStretch) {
  CF_REQUIRE_SHARED(path, "ferret_P0_smooth.off");
  const SurfaceMesh s = read_surface(path);
  SurfaceMesh d = s;
  const Eigen::Vector3d diag(1.05, 0.95, 1.0 / (1.05 * 0.95));
  d.V = s.V * diag.asDiagonal();
  // The affine fit recovers the stretch (same vertex ids).
  const AffineFit fit = fit_affine(s.V, d.V);
  EXPECT_LT((fit.A - Eigen::Matrix3d(diag.asDiagonal())).norm(), 1e-12);
  EXPECT_LT(fit.b.norm(), 1e-12);
  const CompareResult r = compare_surfaces(s, d);
  report("ferret", r.a);
  report("ferret stretched", r.b);
  std::cout << "r(A->B) = " << r.r_ab.r << " (area " << r.r_ab_weighted.r << "), r(B->A) = " << r.r_ba.r << " (area "
            << r.r_ba_weighted.r << ")\n";
  ASSERT_EQ(r.status, "OK");
  EXPECT_GT(r.r_ab.r, 0.9);
  EXPECT_GT(r.r_ba.r, 0.9);
  std::cout << "fallbacks A->B: " << r.stats_ab.walked << " walked, " << r.stats_ab.clamped
            << " clamped; B->A: " << r.stats_ba.walked << " walked, " << r.stats_ba.clamped << " clamped\n";
  EXPECT_EQ(r.stats_ab.clamped, 0);
  EXPECT_EQ(r.stats_ba.clamped, 0);
  EXPECT_LT(r.stats_ab.fallbacks() + r.stats_ba.fallbacks(), 10);
}

TEST(RealSurfaces, FoldedCortexRhThroughThePipeline) {
  CF_REQUIRE_SHARED(path, "rh.gii");
  const SurfaceMesh s = read_surface(path);
  ASSERT_EQ(s.num_vertices(), 40962);
  CompareOptions opt;
  opt.global_shape = true;
  const SurfaceAnalysis a = analyze_surface(s, opt, default_smoothing_time(surface_area(s)));
  report("rh.gii", a);
  EXPECT_TRUE(a.check.ok());
  EXPECT_TRUE(a.eig.checks_passed) << "residual " << a.eig.max_residual;
  // Independent reference: scipy.spatial.ConvexHull(V).area = 72105.33491128121 for this file
  // (surface area 72514.9287: GI 1.0057, a gently folded surface).
  EXPECT_NEAR(a.shape.hull_area, 72105.33491128121, 1e-6 * 72105.33491128121);
  EXPECT_NEAR(a.shape.area, 72514.92871067519, 1e-9 * 72514.92871067519);
  EXPECT_GT(a.shape.gyrification_index, 1.0);
  // The status is one the user can act on, never empty.
  EXPECT_TRUE(a.status == "OK" || a.status == "NODAL" || a.status == "GATE") << a.status;
  if (a.selection.ok()) {
    EXPECT_EQ(a.quality.zero_vertices, 0);
  }
}

TEST(RealSurfaces, FetalBrainSurfaceOfTetMesh) {
  CF_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  const SurfaceMesh s = read_surface(path);
  ASSERT_EQ(s.num_vertices(), 1431);
  CompareOptions opt;
  const SurfaceAnalysis a = analyze_surface(s, opt, default_smoothing_time(surface_area(s)));
  report("dhcp_fetal_brain", a);
  EXPECT_TRUE(a.eig.checks_passed);
  EXPECT_EQ(a.selection.nodal_count[0], 2);  // Courant: u1 has exactly two nodal domains
}
