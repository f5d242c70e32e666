// Quickhull and the gyrification index.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "host/analysis/convex_hull.hpp"
#include "host/analysis/icosphere.hpp"
#include "host/analysis/input_check.hpp"
#include "host/core/error.hpp"

using namespace cf;
using namespace cf::analysis;

TEST(ConvexHull, IcosphereVerticesGiveTheIcosphere) {
  const SurfaceMesh s = make_icosphere(5);
  const ConvexHull h = convex_hull(s.V);
  const GlobalShape g = global_shape(s);
  EXPECT_EQ(h.F.rows(), s.F.rows());  // every vertex is extreme; all faces are hull faces
  EXPECT_NEAR(h.area, g.area, 1e-10 * g.area);
  EXPECT_NEAR(h.area, 4 * std::numbers::pi, 2e-3 * 4 * std::numbers::pi);
  EXPECT_NEAR(h.volume, g.volume, 1e-10 * g.volume);
  EXPECT_NEAR(g.gyrification_index, 1.0, 1e-10);
  // The hull is itself a valid closed outward surface.
  SurfaceMesh hs;
  hs.V = s.V;
  hs.F = h.F;
  const SurfaceCheck c = check_surface(hs);
  EXPECT_TRUE(c.ok()) << c.first_problem;
}

TEST(ConvexHull, CubeWithCoplanarAndInteriorPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Eigen::RowVector3d> pts;
  for (int i = 0; i <= 6; ++i)  // 7 x 7 grids on all six faces: many coplanar points
    for (int j = 0; j <= 6; ++j)
      for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
          Eigen::RowVector3d p;
          p[axis] = side;
          p[(axis + 1) % 3] = i / 6.0;
          p[(axis + 2) % 3] = j / 6.0;
          pts.push_back(p);
        }
  for (int i = 0; i < 500; ++i) pts.emplace_back(U(rng), U(rng), U(rng));
  MatX3r P(static_cast<Eigen::Index>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = pts[i];
  const ConvexHull h = convex_hull(P);
  EXPECT_NEAR(h.area, 6.0, 1e-12);
  EXPECT_NEAR(h.volume, 1.0, 1e-12);
}

TEST(ConvexHull, FoldedSurfaceHasGyrificationAboveOne) {
  const SurfaceMesh s = make_brainlike_surface(5, 0.08, 12.0);
  const GlobalShape g = global_shape(s);
  EXPECT_GT(g.gyrification_index, 1.01);
  EXPECT_LT(g.volume, g.hull_volume);
  EXPECT_GT(g.volume, 0);
  // Random points on a sphere: hull area approaches 4 pi r^2 from below.
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0, 1);
  MatX3r P(20000, 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    Eigen::RowVector3d p(N(rng), N(rng), N(rng));
    P.row(i) = 2.0 * p.normalized();
  }
  const ConvexHull h = convex_hull(P);
  EXPECT_LT(h.area, 16 * std::numbers::pi);
  EXPECT_GT(h.area, 16 * std::numbers::pi * 0.998);
}

TEST(ConvexHull, DegenerateInputRefused) {
  MatX3r P(5, 3);
  P << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0.5, 0.5, 0;
  EXPECT_THROW(convex_hull(P), DataError);
  EXPECT_THROW(convex_hull(MatX3r(P.topRows(3))), DataError);
}
