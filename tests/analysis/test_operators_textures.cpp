// Operators (K, M, ML, Amix) and curvature textures A1, A2 against analytic values.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <map>
#include <numbers>

#include "host/analysis/correlation.hpp"
#include "host/analysis/icosphere.hpp"
#include "host/analysis/operators.hpp"
#include "host/analysis/textures.hpp"
#include "host/analysis/topology.hpp"
#include "host/core/error.hpp"

using namespace cf;
using namespace cf::analysis;

namespace {
Eigen::VectorXd a2_of(const SurfaceMesh& s) {
  const SurfaceOperators op = assemble_operators(s);
  return mean_curvature_cotangent(s, op, vertex_normals_area_weighted(s));
}

// A closed cube [0,1]^3 whose faces are n x n grids (triangulated, outward). Vertices strictly
// inside a face are planar.
SurfaceMesh grid_cube(int n, std::vector<char>* interior) {
  SurfaceMesh s;
  std::vector<Eigen::Vector3d> P;
  std::vector<Eigen::Vector3i> T;
  std::map<std::array<long, 3>, int> id;
  interior->clear();
  auto vid = [&](const Eigen::Vector3d& p, bool inner) {
    std::array<long, 3> k = {std::lround(p.x() * n), std::lround(p.y() * n), std::lround(p.z() * n)};
    auto it = id.find(k);
    if (it != id.end()) return it->second;
    P.push_back(p);
    interior->push_back(inner);
    id.emplace(k, static_cast<int>(P.size()) - 1);
    return static_cast<int>(P.size()) - 1;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          int q[4];
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int c = 0; c < 4; ++c) {
            Eigen::Vector3d p;
            p[axis] = side;
            p[u] = double(i + di[c]) / n;
            p[v] = double(j + dj[c]) / n;
            const int ii = i + di[c], jj = j + dj[c];
            q[c] = vid(p, ii > 0 && ii < n && jj > 0 && jj < n);
          }
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
          if (side == 1) {
            T.push_back({q[0], q[1], q[2]});
            T.push_back({q[0], q[2], q[3]});
          } else {
            T.push_back({q[0], q[2], q[1]});
            T.push_back({q[0], q[3], q[2]});
          }
        }
    }
  s.V.resize(static_cast<Eigen::Index>(P.size()), 3);
  for (size_t i = 0; i < P.size(); ++i) s.V.row(i) = P[i].transpose();
  s.F.resize(static_cast<Eigen::Index>(T.size()), 3);
  for (size_t f = 0; f < T.size(); ++f) s.F.row(f) = T[f].transpose();
  return s;
}
}  // namespace

TEST(Operators, IdentitiesOnEllipsoid) {
  const SurfaceMesh s = make_ellipsoid(3, 1.0, 0.8, 0.6);
  const SurfaceOperators op = assemble_operators(s);
  const Eigen::Index n = s.V.rows();
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(n);
  const double area = op.face_area.sum();
  EXPECT_LT((op.K * one).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(one.dot(op.M * one), area, 1e-12 * area);
  EXPECT_NEAR(op.ML.sum(), area, 1e-12 * area);
  EXPECT_NEAR(op.area_mixed.sum(), area, 1e-12 * area);
  EXPECT_EQ(op.clamped_faces, 0);
  // Symmetric and PSD: smallest eigenvalue of the dense K is ~0, none negative.
  const Eigen::MatrixXd Kd = op.K;
  EXPECT_LT((Kd - Kd.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Kd, Eigen::EigenvaluesOnly);
  EXPECT_GT(es.eigenvalues()[0], -1e-12);
  EXPECT_LT(std::abs(es.eigenvalues()[0]), 1e-12);
  EXPECT_GT(es.eigenvalues()[1], 1e-3);
  // M is the mass of linear functions: x^T M 1 = integral of x = 0 on a centred ellipsoid,
  // and K x . x = integral |grad x|^2 > 0.
  const Eigen::VectorXd x = s.V.col(0);
  EXPECT_NEAR(one.dot(op.M * x), 0.0, 1e-12);
  EXPECT_GT(x.dot(op.K * x), 0);
}

TEST(Operators, AssemblyIsDeterministic) {
  const SurfaceMesh s = make_brainlike_surface(4);
  const SurfaceOperators a = assemble_operators(s), b = assemble_operators(s);
  ASSERT_EQ(a.K.nonZeros(), b.K.nonZeros());
  for (Eigen::Index i = 0; i < a.K.nonZeros(); ++i) EXPECT_EQ(a.K.valuePtr()[i], b.K.valuePtr()[i]);
  EXPECT_EQ((a.ML - b.ML).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Operators, DegenerateTriangleIsClamped) {
  SurfaceMesh s = make_icosphere(2);
  const index_t a = s.F(0, 0), b = s.F(0, 1), c = s.F(0, 2);
  s.V.row(a) = 0.5 * (s.V.row(b) + s.V.row(c));
  const SurfaceOperators op = assemble_operators(s);
  EXPECT_GE(op.clamped_faces, 1);
  EXPECT_TRUE(Eigen::MatrixXd(op.K).allFinite());
  EXPECT_TRUE(op.area_mixed.allFinite());
}

TEST(TexturesA2, UnitIcosphere10242) {
  const SurfaceMesh s = make_icosphere(5);
  ASSERT_EQ(s.V.rows(), 10242);
  const Eigen::VectorXd H = a2_of(s);
  // analysis.md: max |H r - 1| = 2.2e-6 at 10 242 vertices.
  EXPECT_LT((H.array() - 1.0).abs().maxCoeff(), 1e-5);
}

TEST(TexturesA2, ScalesAsInverseRadius) {
  const Eigen::VectorXd H1 = a2_of(make_icosphere(4, 1.0));
  const Eigen::VectorXd H7 = a2_of(make_icosphere(4, 7.0));
  EXPECT_LT((7.0 * H7 - H1).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(H1.minCoeff(), 0);  // positive on convex parts
}

TEST(TexturesA1, SphereMeanMatchesAsinOfHalfEdge) {
  const SurfaceMesh s = make_icosphere(5);
  const VertexAdjacency adj = vertex_adjacency(s.num_vertices(), s.F);
  const Eigen::VectorXd a = normal_edge_angle(s, adj, vertex_normals_area_weighted(s));
  const MatX2i E = unique_edges(s.F);
  double hbar = 0;
  for (Eigen::Index e = 0; e < E.rows(); ++e) hbar += (s.V.row(E(e, 0)) - s.V.row(E(e, 1))).norm();
  hbar /= E.rows();
  // analysis.md: mean 1.887e-2 vs asin(hbar / 2r) = 1.888e-2.
  EXPECT_NEAR(a.mean(), std::asin(hbar / 2.0), 2e-4);
  EXPECT_NEAR(a.mean(), 1.887e-2, 1e-4);
  EXPECT_GT(a.minCoeff(), 0);
  // Curvature units: 2 sin(a)/hbar ~ 1/r.
  const Eigen::VectorXd k = normal_edge_angle_curvature(s, adj, a);
  EXPECT_NEAR(k.mean(), 1.0, 1e-2);
}

TEST(Textures, PlanarVerticesGiveZero) {
  std::vector<char> inner;
  const SurfaceMesh s = grid_cube(6, &inner);
  const VertexAdjacency adj = vertex_adjacency(s.num_vertices(), s.F);
  const MatX3r N = vertex_normals_area_weighted(s);
  const Eigen::VectorXd a1 = normal_edge_angle(s, adj, N);
  const Eigen::VectorXd a2 = a2_of(s);
  int checked = 0;
  for (Eigen::Index v = 0; v < s.V.rows(); ++v) {
    if (!inner[v]) continue;
    ++checked;
    EXPECT_LT(std::abs(a1[v]), 1e-14) << v;
    EXPECT_LT(std::abs(a2[v]), 1e-12) << v;
  }
  EXPECT_EQ(checked, 6 * 25);
  // Corners are convex: both textures positive there.
  for (Eigen::Index v = 0; v < s.V.rows(); ++v)
    if ((s.V.row(v).array() == 0 || s.V.row(v).array() == 1).all()) {
      EXPECT_GT(a1[v], 0);
      EXPECT_GT(a2[v], 0);
    }
}

TEST(Textures, EllipsoidMatchesAnalyticMeanCurvature) {
  const SurfaceMesh s = make_ellipsoid(5, 1.0, 0.8, 0.6);
  const std::vector<real_t> Hx = ellipsoid_mean_curvature(s.V, 1.0, 0.8, 0.6);
  const Eigen::VectorXd exact = Eigen::Map<const Eigen::VectorXd>(Hx.data(), Hx.size());
  const Eigen::VectorXd a2 = a2_of(s);
  const Correlation r2 = pearson(a2, exact);
  ASSERT_TRUE(r2.ok);
  EXPECT_GT(r2.r, 0.9999);  // analysis.md: > 0.99998
  const VertexAdjacency adj = vertex_adjacency(s.num_vertices(), s.F);
  const Eigen::VectorXd a1 = normal_edge_angle(s, adj, vertex_normals_area_weighted(s));
  const Correlation r1 = pearson(a1, exact);
  EXPECT_GT(r1.r, 0.97);  // analysis.md: A1 > 0.97
  // Sanity of the analytic formula: at the tip (1,0,0) H = (a/b^2 + a/c^2)/2.
  EXPECT_NEAR(ellipsoid_mean_curvature(MatX3r(Eigen::RowVector3d(1, 0, 0)), 1.0, 0.8, 0.6)[0],
              0.5 * (1 / 0.64 + 1 / 0.36), 1e-14);
}
