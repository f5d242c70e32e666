// The Qhull-based convex hull on real and adversarial point sets: a real surface with many
// nearly coplanar points, points on a plane, coincident points, 1e5 points on a sphere with
// 1e-12 jitter, and magnitudes from 1e-150 to 1e300.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "host/analysis/convex_hull.hpp"
#include "host/analysis/icosphere.hpp"
#include "host/core/error.hpp"
#include "host/io/mesh_io.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "testutil.hpp"

using namespace cf;
using namespace cf::analysis;

namespace {

// The hull as a surface over the input points: closed, consistently oriented, outward (positive
// enclosed volume equal to h.volume), and every input point inside or on it: its distance
// beyond any hull triangle's plane is at most rel_tol x the bounding-box diagonal (checked
// against every triangle, or every k-th of them so that at most ~2000 are checked: O(P x 2000)).
void expect_valid_hull(const MatX3r& P, const ConvexHull& h, double rel_tol) {
  SurfaceMesh s;
  s.V = P;
  s.F = h.F;
  EXPECT_EQ(check_closed_oriented_manifold(s), "");
  EXPECT_GT(h.volume, 0);
  EXPECT_NEAR(enclosed_volume(s), h.volume, 1e-12 * h.volume);
  EXPECT_NEAR(surface_area(s), h.area, 1e-12 * h.area);
  const double diag = (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
  double worst = 0;
  const Eigen::Index stride = std::max<Eigen::Index>(1, h.F.rows() / 2000);
  for (Eigen::Index f = 0; f < h.F.rows(); f += stride) {
    const Eigen::RowVector3d a = P.row(h.F(f, 0)), b = P.row(h.F(f, 1)), c = P.row(h.F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    if (!(len > 0)) continue;  // a zero-area triangle of Qt's triangulation has no plane
    const Eigen::VectorXd d = ((P.rowwise() - a) * (n / len).transpose());
    worst = std::max(worst, d.maxCoeff());
  }
  EXPECT_LE(worst, rel_tol * diag) << "a point lies outside the hull";
}

MatX3r sphere_points(int n, double radius, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(-1, 1);
  MatX3r P(n, 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    Eigen::RowVector3d p(N(rng), N(rng), N(rng));
    P.row(i) = radius * (p.normalized() + jitter * Eigen::RowVector3d(U(rng), U(rng), U(rng)));
  }
  return P;
}

}  // namespace

// The dHCP fetal surface plus 75 000 points on its triangles (random barycentric positions,
// rounded: on the hull's faces they are coplanar only to within rounding, as on a finely meshed
// real surface): the hull is that of the surface vertices alone.
TEST(ConvexHullRobust, RealSurfaceWithManyNearlyCoplanarPoints) {
  CF_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  const SurfaceMesh s = extract_surface(load_tet_mesh(path)).surface;
  const ConvexHull h0 = convex_hull(s.V);
  expect_valid_hull(s.V, h0, 1e-12);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  const Eigen::Index extra = 75000;
  MatX3r P(s.V.rows() + extra, 3);
  P.topRows(s.V.rows()) = s.V;
  for (Eigen::Index i = 0; i < extra; ++i) {
    const Eigen::Index f = i % s.F.rows();
    double u = U(rng), v = U(rng);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    P.row(s.V.rows() + i) = (1 - u - v) * s.V.row(s.F(f, 0)) + u * s.V.row(s.F(f, 1)) + v * s.V.row(s.F(f, 2));
  }
  // Also points on the hull's own triangles: exactly the nearly coplanar case.
  MatX3r Q(P.rows() + 20 * h0.F.rows(), 3);
  Q.topRows(P.rows()) = P;
  for (Eigen::Index k = 0; k < 20 * h0.F.rows(); ++k) {
    const Eigen::Index f = k % h0.F.rows();
    double u = U(rng), v = U(rng);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    Q.row(P.rows() + k) = (1 - u - v) * s.V.row(h0.F(f, 0)) + u * s.V.row(h0.F(f, 1)) + v * s.V.row(h0.F(f, 2));
  }
  const ConvexHull h = convex_hull(Q);
  expect_valid_hull(Q, h, 1e-12);
  EXPECT_NEAR(h.area, h0.area, 1e-9 * h0.area);
  EXPECT_NEAR(h.volume, h0.volume, 1e-9 * h0.volume);
  // GI of the real surface: folded, so above 1 (the surface area exceeds the hull's).
  const GlobalShape g = global_shape(s);
  EXPECT_GT(g.gyrification_index, 1.0);
  EXPECT_EQ(g.hull_area, h0.area);
}

TEST(ConvexHullRobust, PointsOnAPlaneAreRefused) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  MatX3r P(1000, 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i) P.row(i) << U(rng), U(rng), 0.25 * U(rng) + 2 * U(rng);
  // z = 0.25 x + 2 y exactly up to rounding: a tilted plane.
  for (Eigen::Index i = 0; i < P.rows(); ++i) P(i, 2) = 0.25 * P(i, 0) + 2 * P(i, 1);
  try {
    (void)convex_hull(P);
    ADD_FAILURE() << "coplanar points accepted";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "degenerate-points");
    EXPECT_NE(std::string(e.what()).find("coplanar"), std::string::npos) << e.what();
  }
}

TEST(ConvexHullRobust, CoincidentPoints) {
  MatX3r same(50, 3);
  same.rowwise() = Eigen::RowVector3d(1, 2, 3);
  EXPECT_THROW((void)convex_hull(same), DataError);
  // Each corner of a tetrahedron 100 times: the hull is the tetrahedron.
  MatX3r P(400, 3);
  const double c[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (Eigen::Index i = 0; i < P.rows(); ++i) P.row(i) << c[i % 4][0], c[i % 4][1], c[i % 4][2];
  const ConvexHull h = convex_hull(P);
  EXPECT_EQ(h.F.rows(), 4);
  EXPECT_NEAR(h.volume, 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(h.area, 1.5 + std::sqrt(3.0) / 2, 1e-14);
  expect_valid_hull(P, h, 1e-12);
}

TEST(ConvexHullRobust, HundredThousandPointsOnASphereWithTinyJitter) {
  const MatX3r P = sphere_points(100000, 1.0, 1e-12, 17);
  const ConvexHull h = convex_hull(P);
  expect_valid_hull(P, h, 1e-11);
  EXPECT_LT(h.area, 4 * std::numbers::pi);
  EXPECT_GT(h.area, 4 * std::numbers::pi * (1 - 1e-3));
  EXPECT_LT(h.volume, 4 * std::numbers::pi / 3);
  EXPECT_GT(h.volume, 4 * std::numbers::pi / 3 * (1 - 1e-3));
}

TEST(ConvexHullRobust, ExtremeMagnitudes) {
  const MatX3r P = sphere_points(2000, 1.0, 0.0, 23);
  const ConvexHull h = convex_hull(P);
  // Powers of two scale exactly: the same triangles, area x 4^k, volume x 8^k, to the bit.
  for (int k : {-330, -300, 300, 330}) {
    const MatX3r Q = std::ldexp(1.0, k) * P;
    const ConvexHull hk = convex_hull(Q);
    EXPECT_EQ(hk.F, h.F) << k;
    EXPECT_EQ(hk.area, std::ldexp(h.area, 2 * k)) << k;
    EXPECT_EQ(hk.volume, std::ldexp(h.volume, 3 * k)) << k;
  }
  // 1e100 and 1e-100 (not powers of two): the same hull up to rounding.
  for (double s : {1e100, 1e-100}) {
    const ConvexHull hs = convex_hull(s * P);
    EXPECT_EQ(hs.F.rows(), h.F.rows()) << s;
    EXPECT_NEAR(hs.area / (s * s), h.area, 1e-12 * h.area) << s;
    EXPECT_NEAR(hs.volume / (s * s * s), h.volume, 1e-12 * h.volume) << s;
  }
  // Near 1e300 the area (~1e600) is not a double, at 1e150 the volume (~1e450), at 1e-150
  // the volume underflows to 0: refused, not inf or 0.
  for (double s : {1e300, 1e150, 1e-150}) {
    try {
      (void)convex_hull(s * P);
      ADD_FAILURE() << "scale " << s << ": an unrepresentable area or volume accepted";
    } catch (const DataError& e) {
      EXPECT_EQ(e.kind(), "degenerate-points");
      EXPECT_NE(std::string(e.what()).find("rescale"), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find("00000000000"), std::string::npos) << "digits spelled out: " << e.what();
    }
  }
}
