// Contact: closest point on a triangle, no pass-through of two surfaces pushed together,
// determinism of the contact scatter, rest-pair exclusion.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <random>

#include "fixtures.hpp"
#include "kernels/contact.hpp"
#include "kernels/solver.hpp"

namespace cf {
namespace {

TEST(Contact, ClosestPointMatchesDenseSamplingWithConsistentBarycentrics) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  const Vec3 a(0, 0, 0), b(1, 0.1, 0), c(0.2, 0.9, 0.1);
  for (int it = 0; it < 300; ++it) {
    const Vec3 p(U(rng), U(rng), U(rng));
    const auto cp = closest_point_on_triangle(p, a, b, c);
    EXPECT_NEAR(cp.u + cp.v + cp.w, 1.0, 1e-14);
    EXPECT_GE(cp.u, -1e-15);
    EXPECT_GE(cp.v, -1e-15);
    EXPECT_GE(cp.w, -1e-15);
    EXPECT_LT((cp.u * a + cp.v * b + cp.w * c - cp.q).norm(), 1e-14);
    double best = 1e9;
    const int n = 200;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Vec3 q = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
        best = std::min(best, (q - p).norm());
      }
    EXPECT_LE((cp.q - p).norm(), best + 1e-12);
    EXPECT_GT((cp.q - p).norm(), best - 1e-2);
  }
  // each Voronoi region once
  EXPECT_EQ(closest_point_on_triangle(Vec3(-1, -1, 0), a, b, c).u, 1.0);
  EXPECT_EQ(closest_point_on_triangle(Vec3(2, 0, 0), a, b, c).v, 1.0);
  EXPECT_EQ(closest_point_on_triangle(Vec3(0.2, 2, 0.1), a, b, c).w, 1.0);
  const auto e = closest_point_on_triangle(Vec3(0.5, -1, 0.3), a, b, c);  // edge ab
  EXPECT_EQ(e.w, 0.0);
  EXPECT_GT(e.u, 0.0);
  EXPECT_GT(e.v, 0.0);
  const auto in = closest_point_on_triangle(Vec3(0.3, 0.3, 1.0), a, b, c);  // interior
  EXPECT_GT(in.u, 0.0);
  EXPECT_GT(in.v, 0.0);
  EXPECT_GT(in.w, 0.0);
}

// Two slabs 4x4x1 cells of 0.25, lower one z in [0, 0.25], upper one z in [0.35, 0.6],
// moving towards each other at relative speed 2.
SolverMesh two_slabs() {
  auto A = test::make_box(4, 4, 1, 1.0, 1.0, 0.25);
  auto B = test::make_box(4, 4, 1, 1.0, 1.0, 0.25, Vec3(0.02, 0.03, 0.35));
  SolverMesh m = A;
  const index_t off = static_cast<index_t>(A.x0.size() / 3);
  m.x0.insert(m.x0.end(), B.x0.begin(), B.x0.end());
  for (index_t t : B.tets) m.tets.push_back(t + off);
  m.depth.assign(m.x0.size() / 3, 0.0);
  m.gr.assign(m.x0.size() / 3, 1.0);
  test::add_boundary(m);
  return m;
}

// min over matching columns (i, j) of z(upper slab bottom) - z(lower slab top), over the run
double min_gap(bool contact, int threads, int steps, std::vector<double>* final_x = nullptr,
               index_t parallel_min_surf_verts = 2048) {
  const auto m = two_slabs();
  auto p = test::test_params(0.25);
  p.contact.enabled = contact;
  p.contact.parallel_min_surf_verts = parallel_min_surf_verts;
  p.min_tets_per_thread = 0;  // use every thread (determinism test)
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  GrowthSolver s(m, p);
  std::vector<real_t> v(m.x0.size(), 0.0);
  const size_t half = m.x0.size() / 6;
  for (size_t i = 0; i < m.x0.size() / 3; ++i) v[3 * i + 2] = i < half ? 1.0 : -1.0;
  s.set_state(m.x0, v, 0, 0);
  double gap = 1e9;
  for (int k = 0; k < steps; ++k) {
    s.step(1);
    for (int j = 0; j <= 4; ++j)
      for (int i = 0; i <= 4; ++i) {
        const size_t top = static_cast<size_t>((1 * 5 + j) * 5 + i);         // lower slab, k = 1
        const size_t bot = half + static_cast<size_t>((0 * 5 + j) * 5 + i);  // upper slab, k = 0
        gap = std::min(gap, s.x()[3 * bot + 2] - s.x()[3 * top + 2]);
      }
  }
  if (contact) {
    EXPECT_GT(s.contact().num_rebuilds(), 1);
    EXPECT_EQ(s.contact().num_excluded_rest_pairs(), 0);
  }
  omp_set_num_threads(saved);
  if (final_x) *final_x = s.x();
  return gap;
}

TEST(Contact, TwoSurfacesPushedTogetherDoNotPassThrough) {
  EXPECT_LT(min_gap(false, 1, 300), -0.1);  // without contact they interpenetrate
  const double gap = min_gap(true, 1, 300);
  EXPECT_GT(gap, 0.0);
  EXPECT_LT(gap, 0.2 * 0.25);  // they did come within hc
}

TEST(Contact, ContactRunIsBitwiseIdenticalAt1And2And4Threads) {
  std::vector<double> x1, x2, x4;
  EXPECT_LT(min_gap(true, 1, 120, &x1), 0.2 * 0.25);  // in contact by then
  min_gap(true, 2, 120, &x2);
  min_gap(true, 4, 120, &x4);
  EXPECT_EQ(std::memcmp(x1.data(), x2.data(), x1.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(x1.data(), x4.data(), x1.size() * sizeof(double)), 0);
}

// The same with the list rebuild and the rebuild check threaded too (they stay serial below
// 2048 surface vertices, which these slabs are): also what the TSan stage checks for races.
TEST(Contact, ThreadedListRebuildGivesTheSameBitsAt1And2And4Threads) {
  std::vector<double> x1, x2, x4;
  min_gap(true, 1, 120, &x1);
  min_gap(true, 2, 120, &x2, 0);
  min_gap(true, 4, 120, &x4, 0);
  EXPECT_EQ(std::memcmp(x1.data(), x2.data(), x1.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(x1.data(), x4.data(), x1.size() * sizeof(double)), 0);
}

TEST(Contact, ProximityListsHoldNearbyFacesButNotIncidentOnes) {
  const auto m = two_slabs();
  ContactState c;
  ContactParams p;
  c.init(m.surf_to_node, m.surf_faces, m.x0.data(), 0.25, p);  // hs = 0.15 > gap 0.1
  size_t cross = 0;
  const index_t nlow = static_cast<index_t>(m.x0.size() / 6);
  for (index_t s = 0; s < c.num_surf_verts(); ++s) {
    for (index_t f : c.pairs_of(s)) {
      for (int k = 0; k < 3; ++k) EXPECT_NE(m.surf_faces[3 * f + k], s);
      const bool s_low = m.surf_to_node[s] < nlow;
      const bool f_low = m.surf_to_node[m.surf_faces[3 * f]] < nlow;
      cross += s_low != f_low ? 1 : 0;
    }
  }
  EXPECT_GT(cross, 50u);
  EXPECT_EQ(c.num_rebuilds(), 1);
}

TEST(Contact, RestPairsWithinContactDistanceAreExcluded) {
  // Two flat tets on either side of triangle (0,1,2): apexes 3 (z = +0.01) and 4 (z = -0.01).
  // Vertex 3 is within hc = 0.04 of the faces (0,1,4), (1,2,4), (2,0,4) at rest, and those
  // contain its ring neighbours 0, 1, 2: rest pairs to exclude.
  SolverMesh m;
  m.x0 = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 0.01, /*apex below*/ 0.3, 0.3, -0.01};
  m.tets = {0, 1, 2, 4, 0, 2, 1, 3};
  for (size_t e = 0; e < 2; ++e) {
    auto X = [&](index_t n) { return Vec3(m.x0[3 * n], m.x0[3 * n + 1], m.x0[3 * n + 2]); };
    const index_t* t = &m.tets[4 * e];
    if ((X(t[1]) - X(t[0])).dot((X(t[2]) - X(t[0])).cross(X(t[3]) - X(t[0]))) < 0)
      std::swap(m.tets[4 * e + 2], m.tets[4 * e + 3]);
  }
  m.depth.assign(5, 0.0);
  m.gr.assign(5, 1.0);
  test::add_boundary(m);
  ContactState on, off;
  ContactParams p;
  on.init(m.surf_to_node, m.surf_faces, m.x0.data(), 0.2, p);
  p.exclude_rest_pairs = false;
  off.init(m.surf_to_node, m.surf_faces, m.x0.data(), 0.2, p);
  EXPECT_GT(on.num_excluded_rest_pairs(), 0);
  EXPECT_GT(off.num_pairs(), on.num_pairs());
}

}  // namespace
}  // namespace cf

namespace cf {
namespace {

// A slab moving towards -y through the plane y = y_mid: with the midplane force its surface
// vertices are pushed back to their starting side; without it the slab passes.
double min_y_through_midplane(bool midplane) {
  auto m = test::make_box(3, 3, 3, 0.75, 0.75, 0.75, Vec3(0, 0.05, 0));
  auto p = test::test_params(0.25);
  p.contact.enabled = true;
  p.contact.midplane = midplane;
  p.contact.y_mid = 0.0;
  GrowthSolver s(m, p);
  std::vector<real_t> v(m.x0.size(), 0.0);
  for (size_t i = 0; i < v.size() / 3; ++i) v[3 * i + 1] = -1.0;
  s.set_state(m.x0, v, 0, 0);
  double ymin = 1e9;
  for (int k = 0; k < 400; ++k) {
    s.step(1);
    for (size_t i = 0; i < s.x().size() / 3; ++i) ymin = std::min(ymin, s.x()[3 * i + 1]);
  }
  return ymin;
}

TEST(Contact, MidplaneKeepsSurfaceOnItsStartingSide) {
  EXPECT_LT(min_y_through_midplane(false), -0.1);
  const double y = min_y_through_midplane(true);
  EXPECT_GT(y, -0.2 * 0.25);  // penetration bounded by about hc
  EXPECT_LT(y, 0.0);          // it did reach the plane
}

}  // namespace
}  // namespace cf
