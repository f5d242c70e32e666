// Tet quality measures against closed forms (regular tet, corner tet, a sliver), mesh-level
// summaries, thread-count independence, and the reference spacing estimate.
#include <omp.h>

#include <cmath>
#include <numbers>

#include "host/mesh/quality.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

using V3 = Eigen::Vector3d;
constexpr double kDeg = 180.0 / std::numbers::pi;

// Regular tet of edge length l (alternate corners of a cube of side l/sqrt(2)), positive.
std::array<V3, 4> regular_tet(double l) {
  const double s = l / std::sqrt(2.0);
  return {V3(0, 0, 0), V3(s, s, 0), V3(0, s, s), V3(s, 0, s)};
}

// A sliver: four nearly coplanar points, a=(1,0,0), b=(-1,0,0), c=(0,-1,eps), d=(0,1,eps)
// (signed volume +2 eps/3).
std::array<V3, 4> sliver(double eps) { return {V3(1, 0, 0), V3(-1, 0, 0), V3(0, -1, eps), V3(0, 1, eps)}; }

TetMesh mesh_of(const std::vector<std::array<V3, 4>>& tets) {
  TetMesh m;
  m.nodes.resize(static_cast<Eigen::Index>(tets.size() * 4), 3);
  m.tets.resize(static_cast<Eigen::Index>(tets.size()), 4);
  for (size_t e = 0; e < tets.size(); ++e)
    for (int k = 0; k < 4; ++k) {
      m.nodes.row(static_cast<Eigen::Index>(4 * e + k)) = tets[e][k].transpose();
      m.tets(static_cast<Eigen::Index>(e), k) = static_cast<index_t>(4 * e + k);
    }
  m.tet_domain.assign(tets.size(), 1);
  m.reset_input_ids();
  m.source = "test";
  return m;
}

TEST(TetQuality, RegularTetHasTextbookValues) {
  for (double l : {1.0, 0.03, 250.0}) {
    const auto t = regular_tet(l);
    ASSERT_GT(signed_tet_volume(t[0], t[1], t[2], t[3]), 0);
    const TetQuality q = tet_quality(t[0], t[1], t[2], t[3]);
    EXPECT_NEAR(q.min_dihedral_deg, std::acos(1.0 / 3.0) * kDeg, 1e-10);  // 70.528779...
    EXPECT_NEAR(q.min_dihedral_deg, 70.5288, 1e-4);
    EXPECT_NEAR(q.radius_ratio, 1.0, 1e-12);
    EXPECT_NEAR(q.min_altitude, std::sqrt(2.0 / 3.0) * l, 1e-12 * l);
    EXPECT_NEAR(q.mean_edge, l, 1e-12 * l);
  }
}

TEST(TetQuality, CornerTetHasClosedFormValues) {
  // (0,0,0),(1,0,0),(0,1,0),(0,0,1): dihedrals 90 (3 edges at the origin) and acos(1/sqrt 3);
  // r_in = 1/(3+sqrt 3), R = sqrt(3)/2, so 3 r_in/R = sqrt(3) - 1; altitude 3V/(sqrt(3)/2).
  const TetQuality q = tet_quality(V3(0, 0, 0), V3(1, 0, 0), V3(0, 1, 0), V3(0, 0, 1));
  EXPECT_NEAR(q.min_dihedral_deg, std::acos(1.0 / std::sqrt(3.0)) * kDeg, 1e-10);
  EXPECT_NEAR(q.radius_ratio, std::sqrt(3.0) - 1.0, 1e-12);
  EXPECT_NEAR(q.min_altitude, 1.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(q.mean_edge, (3.0 + 3.0 * std::sqrt(2.0)) / 6.0, 1e-12);
}

TEST(TetQuality, SliverMatchesClosedForm) {
  // Every face has area sqrt(1+eps^2); the acute dihedrals satisfy
  // sin(theta) = (3/2) V |e| / (A1 A2) = eps sqrt(2+eps^2) / (1+eps^2) (an identity independent
  // of the normal-based computation); circumcentre (0,0,eps/2), R = sqrt(1+eps^2/4),
  // r_in = eps / (2 sqrt(1+eps^2)).
  for (double eps : {1e-2, 1e-4}) {
    const auto t = sliver(eps);
    const TetQuality q = tet_quality(t[0], t[1], t[2], t[3]);
    const double theta = std::asin(eps * std::sqrt(2 + eps * eps) / (1 + eps * eps)) * kDeg;
    EXPECT_NEAR(q.min_dihedral_deg, theta, 1e-9);
    const double rr = 3.0 * eps / (2.0 * std::sqrt(1 + eps * eps) * std::sqrt(1 + eps * eps / 4));
    EXPECT_NEAR(q.radius_ratio, rr, 1e-12);
    EXPECT_NEAR(q.min_altitude, 2.0 * eps / std::sqrt(1 + eps * eps), 1e-14);
    EXPECT_LT(q.radius_ratio, 0.02);
  }
}

TEST(TetQuality, InvertedAndDegenerateTets) {
  auto t = regular_tet(1.0);
  const TetQuality inv = tet_quality(t[0], t[1], t[3], t[2]);
  EXPECT_NEAR(inv.radius_ratio, -1.0, 1e-12);
  EXPECT_NEAR(inv.min_altitude, -std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(inv.min_dihedral_deg, 70.528779, 1e-5);  // angles do not depend on orientation
  const TetQuality flat = tet_quality(V3(0, 0, 0), V3(1, 0, 0), V3(0, 1, 0), V3(1, 1, 0));
  EXPECT_EQ(flat.radius_ratio, 0.0);
  EXPECT_EQ(flat.min_altitude, 0.0);
  EXPECT_EQ(flat.min_dihedral_deg, 0.0);
}

TEST(MeshQuality, SummaryOfRegularSliverAndCorner) {
  const double eps = 1e-2;
  const auto reg = regular_tet(1.0), sl = sliver(eps);
  const std::array<V3, 4> corner = {V3(0, 0, 0), V3(1, 0, 0), V3(0, 1, 0), V3(0, 0, 1)};
  const TetMesh m = mesh_of({reg, sl, corner});
  const MeshQuality q = compute_mesh_quality(m);
  const TetQuality qs = tet_quality(sl[0], sl[1], sl[2], sl[3]);
  EXPECT_EQ(q.num_tets, 3);
  EXPECT_EQ(q.num_inverted, 0);
  EXPECT_EQ(q.worst_tet, 1);
  EXPECT_EQ(q.min_dihedral_tet, 1);
  EXPECT_EQ(q.min_altitude_tet, 1);
  EXPECT_DOUBLE_EQ(q.min_radius_ratio, qs.radius_ratio);
  EXPECT_NEAR(q.max_radius_ratio, 1.0, 1e-12);
  EXPECT_NEAR(q.mean_radius_ratio, (1.0 + qs.radius_ratio + (std::sqrt(3.0) - 1)) / 3.0, 1e-12);
  EXPECT_NEAR(q.max_min_dihedral_deg, 70.528779, 1e-5);
  EXPECT_NEAR(q.mean_dihedral_deg,
              (std::acos(1.0 / 3) + std::acos(1 / std::sqrt(3.0))) * kDeg / 3 + qs.min_dihedral_deg / 3, 1e-10);
  // Radius ratio bins: sliver 0.015 -> 0, corner 0.732 -> 7, regular 1.0 -> 9 (last bin closed).
  const std::array<size64_t, 10> rr{1, 0, 0, 0, 0, 0, 0, 1, 0, 1};
  EXPECT_EQ(q.radius_ratio_hist, rr);
  // Min dihedral bins: sliver 0.81 -> 0, corner 54.7 -> 5, regular 70.5 -> 7.
  const std::array<size64_t, 9> dh{1, 0, 0, 0, 0, 1, 0, 1, 0};
  EXPECT_EQ(q.dihedral_hist, dh);
}

TEST(MeshQuality, InvertedTetCountedAndBinnedLow) {
  auto reg = regular_tet(1.0);
  std::swap(reg[2], reg[3]);
  const MeshQuality q = compute_mesh_quality(mesh_of({regular_tet(1.0), reg}));
  EXPECT_EQ(q.num_inverted, 1);
  EXPECT_EQ(q.worst_tet, 1);
  EXPECT_NEAR(q.min_radius_ratio, -1.0, 1e-12);
  EXPECT_EQ(q.radius_ratio_hist[0], 1);
  EXPECT_EQ(q.radius_ratio_hist[9], 1);
}

TEST(MeshQuality, EmptyMeshGivesDefaults) {
  TetMesh m;
  const MeshQuality q = compute_mesh_quality(m);
  EXPECT_EQ(q.num_tets, 0);
  EXPECT_EQ(q.worst_tet, -1);
}

// Kuhn triangulation of the unit cube: 6 positive tets around the diagonal (0,0,0)-(1,1,1).
TetMesh kuhn_cube() {
  TetMesh m;
  m.nodes.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.nodes.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  m.tets.resize(6, 4);
  for (int p = 0; p < 6; ++p) {
    int v = 0;
    m.tets(p, 0) = 0;
    for (int k = 0; k < 3; ++k) {
      v |= 1 << perms[p][k];
      m.tets(p, k + 1) = v;
    }
  }
  m.tet_domain.assign(6, 1);
  m.reset_input_ids();
  m.source = "kuhn cube";
  validate_tet_mesh(m);
  return m;
}

TEST(MeshQuality, IndependentOfThreadCount) {
  const TetMesh m = kuhn_cube();
  // Make it less uniform so the sums have rounding to differ in.
  TetMesh big;
  const int copies = 2000;
  big.nodes.resize(8 * copies, 3);
  big.tets.resize(6 * copies, 4);
  for (int c = 0; c < copies; ++c) {
    for (int i = 0; i < 8; ++i)
      big.nodes.row(8 * c + i) = m.nodes.row(i) * (1.0 + 1e-3 * c) + Eigen::RowVector3d(3.0 * c, 0.1 * c, 0);
    for (int e = 0; e < 6; ++e)
      for (int k = 0; k < 4; ++k) big.tets(6 * c + e, k) = m.tets(e, k) + 8 * c;
  }
  big.tet_domain.assign(6 * copies, 1);
  big.reset_input_ids();
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const MeshQuality q1 = compute_mesh_quality(big);
  omp_set_num_threads(2);
  const MeshQuality q2 = compute_mesh_quality(big);
  omp_set_num_threads(saved);
  EXPECT_EQ(q1.mean_radius_ratio, q2.mean_radius_ratio);
  EXPECT_EQ(q1.mean_dihedral_deg, q2.mean_dihedral_deg);
  EXPECT_EQ(q1.mean_edge, q2.mean_edge);
  EXPECT_EQ(q1.mean_altitude, q2.mean_altitude);
  EXPECT_EQ(q1.worst_tet, q2.worst_tet);
  EXPECT_EQ(q1.radius_ratio_hist, q2.radius_ratio_hist);
}

TEST(EstimateSpacing, KuhnCubeSurface) {
  // Surface: 12 cube edges of length 1 and 6 face diagonals of length sqrt 2, each once.
  const TetMesh m = kuhn_cube();
  const double mean = (12.0 + 6.0 * std::sqrt(2.0)) / 18.0;
  EXPECT_NEAR(estimate_spacing(m), 0.5 * (mean + 1.0), 1e-14);
  const TetSurface s = extract_surface(m);
  EXPECT_NEAR(mean_edge_length(s.surface), mean, 1e-14);
  EXPECT_NEAR(estimate_spacing(s.surface), 0.5 * (mean + 1.0), 1e-14);
}

}  // namespace
}  // namespace cf
