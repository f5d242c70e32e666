// Surface preparation before meshing: Loop subdivision (counts, closedness, smoothness),
// Taubin smoothing (volume kept within a bound, facets and noise removed), bend angles.
#include <cmath>
#include <random>

#include "host/core/error.hpp"
#include "host/gen/generate.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "host/mesh/surface_prep.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

// Unit cube, 8 vertices, 12 outward triangles (two per face).
SurfaceMesh prep_cube() {
  SurfaceMesh s;
  s.source = "cube";
  s.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) s.V.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  s.F.resize(12, 3);
  s.F << 0, 2, 1, 1, 2, 3,  // z = 0
      4, 5, 6, 5, 7, 6,     // z = 1
      0, 1, 4, 1, 5, 4,     // y = 0
      2, 6, 3, 3, 6, 7,     // y = 1
      0, 4, 2, 2, 4, 6,     // x = 0
      1, 3, 5, 3, 7, 5;     // x = 1
  return s;
}

SurfaceMesh prep_sphere(double h) {
  EllipsoidSpec spec;
  spec.h = h;
  spec.threads = 1;
  spec.algorithm3d = 1;
  SurfaceMesh s = extract_surface(generate_ellipsoid(spec)).surface;
  s.source = "sphere";
  return s;
}

TEST(BendAngles, CubeHasTwelveRightAnglesAndSixFlatDiagonals) {
  const SurfaceMesh c = prep_cube();
  ASSERT_EQ(check_closed_oriented_manifold(c), "");
  ASSERT_GT(enclosed_volume(c), 0);
  const BendAngleStats b = bend_angles(c);
  EXPECT_EQ(b.edges, 18);
  EXPECT_NEAR(b.max_deg, 90.0, 1e-9);
  EXPECT_NEAR(b.mean_deg, 12 * 90.0 / 18, 1e-9);
}

TEST(LoopSubdivision, CountsAndClosedness) {
  const SurfaceMesh c = prep_cube();
  const SurfaceMesh s1 = loop_subdivide(c, 1);
  EXPECT_EQ(s1.num_vertices(), 8 + 18);  // V + E
  EXPECT_EQ(s1.num_faces(), 4 * 12);
  EXPECT_EQ(check_closed_oriented_manifold(s1), "");
  EXPECT_GT(enclosed_volume(s1), 0) << "orientation kept";
  const SurfaceMesh s2 = loop_subdivide(c, 2);
  EXPECT_EQ(s2.num_faces(), 16 * 12);
  EXPECT_EQ(s2.num_vertices(), s1.num_vertices() + (3 * s1.num_faces()) / 2);
  EXPECT_TRUE((loop_subdivide(c, 0).V.array() == c.V.array()).all());
}

TEST(LoopSubdivision, SmoothsAFacetedSphereAndSaysHowMuchItShrinks) {
  // A coarse sphere (edge ~0.4, r = 1): each level must cut the largest bend angle, by about half
  // (a smooth limit surface: the angle scales with the edge length).
  const SurfaceMesh s0 = prep_sphere(0.4);
  const double v0 = enclosed_volume(s0);
  double prev = bend_angles(s0).max_deg;
  SurfaceMesh s = s0;
  for (int level = 1; level <= 3; ++level) {
    s = loop_subdivide(s, 1);
    const double now = bend_angles(s).max_deg;
    EXPECT_LT(now, 0.7 * prev) << "level " << level;
    prev = now;
  }
  // Loop is approximating: the volume shrinks, here by less than 8 % after 3 levels (measured
  // 5.5 %; edges ~0.4 on a unit sphere are much coarser than any brain surface to be meshed).
  const double dv = (enclosed_volume(s) - v0) / v0;
  EXPECT_LT(dv, 0);
  EXPECT_GT(dv, -0.08);
}

TEST(TaubinSmoothing, NoisySphereKeepsVolumeAndLosesItsNoise) {
  SurfaceMesh s = prep_sphere(0.1);
  const double v_clean = enclosed_volume(s);
  const double bend_clean = bend_angles(s).max_deg;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.01, 0.01);  // 10 % of the edge length, radial
  for (index_t v = 0; v < s.num_vertices(); ++v) s.V.row(v) *= 1 + noise(rng);
  const double v_noisy = enclosed_volume(s);
  const double bend_noisy = bend_angles(s).max_deg;
  ASSERT_GT(bend_noisy, 2 * bend_clean) << "the noise must show in the bend angles";
  const SurfaceMesh t = taubin_smooth(s, 10);
  EXPECT_EQ(t.num_vertices(), s.num_vertices());
  EXPECT_TRUE((t.F.array() == s.F.array()).all());
  // The bound documented for `--smooth-taubin 10`: |dV| < 0.5 %.
  EXPECT_LT(std::abs(enclosed_volume(t) - v_noisy) / v_noisy, 0.005);
  EXPECT_LT(std::abs(enclosed_volume(t) - v_clean) / v_clean, 0.005);
  EXPECT_LT(bend_angles(t).max_deg, 0.5 * bend_noisy);
}

TEST(SurfacePrep, BadInputAndBadValues) {
  SurfaceMesh open = prep_cube();
  open.F.conservativeResize(11, 3);
  EXPECT_THROW(loop_subdivide(open, 1), DataError);
  EXPECT_THROW(taubin_smooth(open, 1), DataError);
  EXPECT_THROW(bend_angles(open), DataError);
  EXPECT_THROW(loop_subdivide(prep_cube(), -1), UsageError);
  EXPECT_THROW(taubin_smooth(prep_cube(), -1), UsageError);
  EXPECT_THROW(taubin_smooth(prep_cube(), 1, 0.5, -0.4), UsageError);  // |mu| <= lambda: shrinks
}

}  // namespace
}  // namespace cf
