// Nodal domains (strict rule) and the selection of three eigenfunctions.
#include <gtest/gtest.h>

#include <cmath>

#include "host/analysis/eigensolver.hpp"
#include "host/analysis/icosphere.hpp"
#include "host/analysis/nodal_domains.hpp"
#include "host/analysis/operators.hpp"
#include "host/analysis/selection.hpp"
#include "host/analysis/spherical_map.hpp"
#include "host/core/error.hpp"

using namespace cf;
using namespace cf::analysis;

TEST(NodalDomains, XYOnIcosphereHasFourStrict) {
  const SurfaceMesh s = make_icosphere(4);
  const VertexAdjacency adj = vertex_adjacency(s.num_vertices(), s.F);
  const Eigen::VectorXd xy = s.V.col(0).cwiseProduct(s.V.col(1));
  const NodalDomains nd = nodal_domains(adj, xy);
  EXPECT_EQ(nd.count, 4);
  EXPECT_EQ(nd.positive, 2);
  EXPECT_EQ(nd.negative, 2);
  EXPECT_GT(nd.zero_vertices, 0);  // the great circles x = 0 and y = 0 pass through vertices
  EXPECT_EQ(nd.small_domains, 0);
  index_t labelled = 0;
  for (index_t l : nd.label) labelled += l >= 0;
  EXPECT_EQ(labelled + nd.zero_vertices, s.num_vertices());
}

TEST(NodalDomains, AnyDegreeOneCombinationHasTwo) {
  const SurfaceMesh s = make_icosphere(4);
  const VertexAdjacency adj = vertex_adjacency(s.num_vertices(), s.F);
  const Eigen::Vector3d dirs[] = {{1, 0, 0}, {0, 0, 1}, {1, 1, 0}, {0.3, -0.7, 0.2}, {-1, 2, 3}};
  for (const auto& d : dirs) {
    const Eigen::VectorXd u = s.V * d;
    EXPECT_EQ(nodal_domains(adj, u).count, 2) << d.transpose();
  }
  // A constant has one domain; a zero function none.
  EXPECT_EQ(nodal_domains(adj, Eigen::VectorXd::Ones(s.V.rows())).count, 1);
  EXPECT_EQ(nodal_domains(adj, Eigen::VectorXd::Zero(s.V.rows())).count, 0);
}

TEST(NodalDomains, SmallDomainsFlagged) {
  const SurfaceMesh s = make_icosphere(3);
  const VertexAdjacency adj = vertex_adjacency(s.num_vertices(), s.F);
  Eigen::VectorXd u = Eigen::VectorXd::Ones(s.V.rows());
  u[17] = -1;  // an isolated negative vertex
  const NodalDomains nd = nodal_domains(adj, u);
  EXPECT_EQ(nd.count, 2);
  EXPECT_EQ(nd.small_domains, 1);
}

namespace {
struct Pipeline {
  SurfaceMesh s;
  SurfaceOperators op;
  EigenResult eig;
  Selection sel;
  MapQuality q;
};
Pipeline run(const SurfaceMesh& s) {
  Pipeline p;
  p.s = s;
  p.op = assemble_operators(s);
  p.eig = laplace_beltrami_eigenpairs(p.op.K, p.op.M, s.V);
  p.sel = select_eigenfunctions(p.eig, p.op.M, s.V, vertex_adjacency(s.num_vertices(), s.F));
  if (p.sel.ok()) p.q = map_quality(spherical_map(p.sel), s.F, p.op.face_area);
  return p;
}
}  // namespace

TEST(Selection, Ellipsoid1_08_06PicksFirstThree) {
  const Pipeline p = run(make_ellipsoid(4, 1.0, 0.8, 0.6));
  ASSERT_EQ(p.sel.status, "OK");
  EXPECT_EQ(p.sel.index, (std::array<int, 3>{1, 2, 3}));
  for (int d = 0; d < 3; ++d) EXPECT_GT(std::abs(p.sel.corr[d]), 0.99) << d;
  EXPECT_EQ(p.sel.nodal_count[0], 2);
  EXPECT_EQ(p.q.flipped, 0);
  EXPECT_NEAR(p.q.degree, 1.0, 1e-9);
  EXPECT_TRUE(p.q.bijective);
  EXPECT_TRUE(map_passes_gate(p.q));
}

TEST(Selection, Ellipsoid3_1_08SkipsU2) {
  const Pipeline p = run(make_ellipsoid(4, 3.0, 1.0, 0.8));
  ASSERT_EQ(p.sel.status, "OK");
  EXPECT_EQ(p.sel.nodal_count[1], 3);  // u2 ~ x^2: two caps and a belt
  EXPECT_EQ(p.sel.index, (std::array<int, 3>{1, 3, 4}));
  EXPECT_TRUE(p.q.bijective);
  EXPECT_EQ(p.q.flipped, 0);
  EXPECT_NEAR(p.q.degree, 1.0, 1e-9);
}

TEST(Selection, DegenerateSphereClusterIsAligned) {
  // On the sphere u1..u3 span {x, y, z} in an arbitrary rotation; Procrustes aligns them.
  const Pipeline p = run(make_icosphere(4));
  ASSERT_EQ(p.sel.status, "OK");
  ASSERT_FALSE(p.sel.clusters.empty());
  EXPECT_EQ(p.sel.clusters[0], (std::array<int, 2>{1, 3}));
  for (int d = 0; d < 3; ++d) EXPECT_GT(std::abs(p.sel.corr[d]), 0.999999) << d;
  EXPECT_TRUE(p.q.bijective);
}

TEST(Selection, FewerThanThreeCandidatesIsNodal) {
  // Synthetic: eigen "basis" whose u1..u6 all have 4 domains except two.
  const SurfaceMesh s = make_icosphere(3);
  const SurfaceOperators op = assemble_operators(s);
  EigenResult eig;
  const Eigen::Index n = s.V.rows();
  eig.values = Eigen::VectorXd::LinSpaced(8, 0.0, 7.0);
  eig.vectors.resize(n, 8);
  eig.vectors.col(0).setOnes();
  const Eigen::VectorXd x = s.V.col(0), y = s.V.col(1), z = s.V.col(2);
  eig.vectors.col(1) = x;
  eig.vectors.col(2) = x.cwiseProduct(y);
  eig.vectors.col(3) = y.cwiseProduct(z);
  eig.vectors.col(4) = x.cwiseProduct(z);
  eig.vectors.col(5) = y;
  eig.vectors.col(6) = x.cwiseProduct(y).cwiseProduct(z);
  eig.vectors.col(7) = z;
  const Selection sel = select_eigenfunctions(eig, op.M, s.V, vertex_adjacency(s.num_vertices(), s.F));
  EXPECT_EQ(sel.status, "NODAL");
  EXPECT_EQ(sel.candidates, (std::vector<int>{1, 5}));
  EXPECT_THROW(spherical_map(sel), NumericalError);
}
