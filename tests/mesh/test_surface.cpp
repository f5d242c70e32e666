// Surface extraction, normalisation and reordering: identities on hand-made meshes and facts
// measured on the real meshes in ../shared/data.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <numeric>
#include <random>
#include <set>

#include "host/core/error.hpp"
#include "host/io/mesh_io.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/reorder.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

// n x n x n cubes, each split into 6 Kuhn tets along its main diagonal; tets made positive.
TetMesh kuhn_grid(int n, double h = 1.0) {
  TetMesh m;
  const int np = n + 1;
  m.nodes.resize(np * np * np, 3);
  auto id = [&](int i, int j, int k) { return static_cast<index_t>(i + np * (j + np * k)); };
  for (int k = 0; k < np; ++k)
    for (int j = 0; j < np; ++j)
      for (int i = 0; i < np; ++i) m.nodes.row(id(i, j, k)) << i * h, j * h, k * h;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  std::vector<std::array<index_t, 4>> tets;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (auto& p : perms) {
          int c[3] = {0, 0, 0};
          std::array<index_t, 4> t;
          t[0] = id(i, j, k);
          for (int s = 0; s < 3; ++s) {
            c[p[s]] = 1;
            t[static_cast<size_t>(s) + 1] = id(i + c[0], j + c[1], k + c[2]);
          }
          tets.push_back(t);
        }
  m.tets.resize(static_cast<Eigen::Index>(tets.size()), 4);
  for (size_t e = 0; e < tets.size(); ++e) {
    auto t = tets[e];
    if (signed_tet_volume(m.nodes.row(t[0]), m.nodes.row(t[1]), m.nodes.row(t[2]), m.nodes.row(t[3])) < 0)
      std::swap(t[2], t[3]);
    for (int c2 = 0; c2 < 4; ++c2) m.tets(static_cast<Eigen::Index>(e), c2) = t[static_cast<size_t>(c2)];
  }
  m.tet_domain.assign(tets.size(), 1);
  m.reset_input_ids();
  m.source = "kuhn_grid";
  return m;
}

TEST(Surface, SingleTetHasFourOutwardFaces) {
  TetMesh m;
  m.nodes.resize(4, 3);
  m.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.tets.resize(1, 4);
  m.tets << 0, 1, 2, 3;
  m.reset_input_ids();
  TetSurface s = extract_surface(m);
  EXPECT_EQ(s.surface.num_faces(), 4);
  EXPECT_EQ(s.surface.num_vertices(), 4);
  EXPECT_NEAR(enclosed_volume(s.surface), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(total_tet_volume(m), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(surface_area(s.surface), 1.5 + std::sqrt(3.0) / 2, 1e-14);
}

TEST(Surface, KuhnCubeEnclosesTetVolumeWithOutwardNormals) {
  TetMesh m = kuhn_grid(3, 0.5);
  TetSurface s = extract_surface(m);
  // A 3x3x3 grid of cubes: 6 faces x 9 squares x 2 triangles, (n+1)^3 - (n-1)^3 boundary nodes.
  EXPECT_EQ(s.surface.num_faces(), 6 * 9 * 2);
  EXPECT_EQ(s.surface.num_vertices(), 64 - 8);
  EXPECT_NEAR(total_tet_volume(m), 3.375, 1e-13);
  EXPECT_NEAR(enclosed_volume(s.surface), 3.375, 1e-13);
  EXPECT_NEAR(surface_area(s.surface), 6 * 2.25, 1e-13);
  EXPECT_TRUE(check_closed_oriented_manifold(s.surface).empty());
  EXPECT_EQ(count_components(s.surface), 1);
  const Eigen::RowVector3d c(0.75, 0.75, 0.75);
  for (index_t v = 0; v < s.surface.num_vertices(); ++v) {
    EXPECT_NEAR(s.vertex_normals.row(v).norm(), 1.0, 1e-14);
    EXPECT_GT(s.vertex_normals.row(v).dot(s.surface.V.row(v) - c), 0.0) << "vertex " << v;
    // maps are mutually inverse
    NodeId n = s.surf_to_node[static_cast<size_t>(v)];
    EXPECT_EQ(s.node_to_surf[static_cast<size_t>(n.v)].v, v);
    EXPECT_EQ(s.surface.V.row(v), m.nodes.row(n.v));
  }
  // Face normals point away from the centre and each face's tet owns its three nodes.
  for (index_t f = 0; f < s.surface.num_faces(); ++f) {
    Eigen::RowVector3d a = s.surface.V.row(s.surface.F(f, 0)), b = s.surface.V.row(s.surface.F(f, 1)),
                       d = s.surface.V.row(s.surface.F(f, 2));
    EXPECT_GT((b - a).cross(d - a).dot((a + b + d) / 3 - c), 0.0);
    const index_t t = s.face_tet[static_cast<size_t>(f)].v;
    for (int k = 0; k < 3; ++k) {
      const index_t node = s.surf_to_node[static_cast<size_t>(s.surface.F(f, k))].v;
      EXPECT_TRUE((m.tets.row(t).array() == node).any());
    }
  }
  // Interior nodes have no surface vertex.
  index_t interior = 0;
  for (auto sv : s.node_to_surf) interior += !sv.valid();
  EXPECT_EQ(interior, 8);
}

TEST(Surface, TwoTetsSharingOnlyAnEdgeAreNonManifold) {
  TetMesh m;
  m.nodes.resize(6, 3);
  m.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0;
  m.tets.resize(2, 4);
  m.tets << 0, 1, 2, 3, 0, 3, 4, 5;  // share edge (0, 3)
  for (index_t e = 0; e < 2; ++e)
    if (signed_tet_volume(m.nodes.row(m.tets(e, 0)), m.nodes.row(m.tets(e, 1)), m.nodes.row(m.tets(e, 2)),
                          m.nodes.row(m.tets(e, 3))) < 0)
      std::swap(m.tets(e, 2), m.tets(e, 3));
  m.reset_input_ids();
  m.source = "edge.mesh";
  try {
    extract_surface(m);
    FAIL() << "expected a non-manifold error";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "non-manifold");
    EXPECT_NE(std::string(e.what()).find("edge.mesh"), std::string::npos) << e.what();
  }
}

TEST(Surface, TwoTetsSharingOnlyAVertexAreNonManifold) {
  TetMesh m;
  m.nodes.resize(7, 3);
  m.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1;
  m.tets.resize(2, 4);
  m.tets << 0, 1, 2, 3, 0, 4, 5, 6;
  for (index_t e = 0; e < 2; ++e)
    if (signed_tet_volume(m.nodes.row(m.tets(e, 0)), m.nodes.row(m.tets(e, 1)), m.nodes.row(m.tets(e, 2)),
                          m.nodes.row(m.tets(e, 3))) < 0)
      std::swap(m.tets(e, 2), m.tets(e, 3));
  m.reset_input_ids();
  try {
    extract_surface(m);
    FAIL() << "expected a non-manifold error";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "non-manifold");
    EXPECT_NE(std::string(e.what()).find("vertex 1 "), std::string::npos) << e.what();
  }
}

TEST(Surface, FileTriangleListIsCheckedAgainstTheDerivedSurface) {
  TetMesh m = kuhn_grid(1);
  TetSurface s = extract_surface(m);
  m.file_triangles.resize(s.surface.num_faces(), 3);
  for (index_t f = 0; f < s.surface.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) m.file_triangles(f, k) = s.surf_to_node[static_cast<size_t>(s.surface.F(f, k))].v;
  EXPECT_NO_THROW(extract_surface(m));
  m.file_triangles.row(3) << 0, 1, 7;  // an interior triangle
  try {
    extract_surface(m);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "surface-mismatch");
    EXPECT_NE(std::string(e.what()).find("listed triangle 4"), std::string::npos) << e.what();
  }
}

TEST(Normalize, CentresAndScalesLargestHalfExtentToOne) {
  TetMesh m = kuhn_grid(2, 3.0);
  m.nodes.col(0) *= 2.0;
  m.nodes.rowwise() += Eigen::RowVector3d(10, -5, 7);
  const MatX3r orig = m.nodes;
  Normalization n = normalize_mesh(m);
  EXPECT_NEAR(n.scale, 6.0, 1e-14);  // x extent 12 -> half extent 6
  EXPECT_NEAR(m.nodes.colwise().mean().norm(), 0.0, 1e-14);
  EXPECT_NEAR(m.nodes.cwiseAbs().maxCoeff(), 1.0, 1e-15);
  MatX3r back = m.nodes;
  denormalize_positions(back, n);
  EXPECT_LT((back - orig).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(Reorder, KeepsInputIdsAndGeometryAndCutsBandwidth) {
  TetMesh m = kuhn_grid(6);
  // Shuffle node numbering to destroy locality, keeping the mesh valid.
  std::mt19937 rng(7);
  std::vector<index_t> perm(static_cast<size_t>(m.num_nodes()));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  TetMesh sh = m;
  for (index_t i = 0; i < m.num_nodes(); ++i) sh.nodes.row(perm[static_cast<size_t>(i)]) = m.nodes.row(i);
  for (index_t e = 0; e < m.num_tets(); ++e)
    for (int k = 0; k < 4; ++k) sh.tets(e, k) = perm[static_cast<size_t>(m.tets(e, k))];
  sh.reset_input_ids();
  const TetMesh before = sh;
  ReorderReport r = reorder_for_locality(sh);
  EXPECT_LT(r.bandwidth_after * 3, r.bandwidth_before) << r.bandwidth_before << " -> " << r.bandwidth_after;
  // Node i of the reordered mesh is input node node_input_id[i].
  std::vector<char> seen(static_cast<size_t>(sh.num_nodes()), 0);
  for (index_t i = 0; i < sh.num_nodes(); ++i) {
    const index_t in = sh.node_input_id[static_cast<size_t>(i)];
    ASSERT_GE(in, 0);
    seen[static_cast<size_t>(in)] = 1;
    EXPECT_EQ(sh.nodes.row(i), before.nodes.row(in));
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), sh.num_nodes());
  // Tet j is input tet tet_input_id[j], with the same input nodes in the same order.
  for (index_t e = 0; e < sh.num_tets(); ++e) {
    const index_t in = sh.tet_input_id[static_cast<size_t>(e)];
    for (int k = 0; k < 4; ++k) EXPECT_EQ(sh.node_input_id[static_cast<size_t>(sh.tets(e, k))], before.tets(in, k));
  }
  EXPECT_NEAR(total_tet_volume(sh), total_tet_volume(before), 1e-12);
  // Tets are sorted by their smallest node.
  for (index_t e = 1; e < sh.num_tets(); ++e) EXPECT_LE(sh.tets.row(e - 1).minCoeff(), sh.tets.row(e).minCoeff());
}

TEST(Reorder, HilbertIndexVisitsEveryCellOnceThroughFaceNeighbours) {
  // Order-3 curve on the 8^3 grid: a bijection onto [0, 512) whose consecutive cells share a face.
  const int bits = 3, side = 1 << bits;
  std::vector<std::array<int, 3>> cell_of(static_cast<size_t>(side * side * side), {-1, -1, -1});
  for (int x = 0; x < side; ++x)
    for (int y = 0; y < side; ++y)
      for (int z = 0; z < side; ++z) {
        const std::uint64_t h = hilbert_index_3d(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y),
                                                 static_cast<std::uint32_t>(z), bits);
        ASSERT_LT(h, cell_of.size());
        ASSERT_EQ(cell_of[h][0], -1) << "index " << h << " given twice";
        cell_of[h] = {x, y, z};
      }
  EXPECT_EQ(cell_of.front(), (std::array<int, 3>{0, 0, 0}));
  for (size_t h = 1; h < cell_of.size(); ++h) {
    int dist = 0;
    for (int a = 0; a < 3; ++a) dist += std::abs(cell_of[h][a] - cell_of[h - 1][a]);
    EXPECT_EQ(dist, 1) << "cells " << h - 1 << " and " << h;
  }
}

TEST(Reorder, ParsesOrderingNames) {
  NodeOrdering o = NodeOrdering::Hilbert;
  EXPECT_TRUE(parse_node_ordering("rcm", &o));
  EXPECT_EQ(o, NodeOrdering::Rcm);
  EXPECT_TRUE(parse_node_ordering("hilbert", &o));
  EXPECT_EQ(o, NodeOrdering::Hilbert);
  EXPECT_FALSE(parse_node_ordering("morton", &o));
  EXPECT_FALSE(parse_node_ordering("RCM", &o));
}

TEST(Reorder, HilbertKeepsInputIdsAndGeometryAndRestoresLocality) {
  TetMesh m = kuhn_grid(8);
  std::mt19937 rng(11);
  std::vector<index_t> perm(static_cast<size_t>(m.num_nodes()));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  TetMesh sh = m;
  for (index_t i = 0; i < m.num_nodes(); ++i) sh.nodes.row(perm[static_cast<size_t>(i)]) = m.nodes.row(i);
  for (index_t e = 0; e < m.num_tets(); ++e)
    for (int k = 0; k < 4; ++k) sh.tets(e, k) = perm[static_cast<size_t>(m.tets(e, k))];
  sh.reset_input_ids();
  const TetMesh before = sh;
  // Mean node-index span of a tet (max - min): the gather distance the solver sees.
  auto mean_span = [](const TetMesh& t) {
    double s = 0;
    for (index_t e = 0; e < t.num_tets(); ++e) s += t.tets.row(e).maxCoeff() - t.tets.row(e).minCoeff();
    return s / t.num_tets();
  };
  TetMesh again = sh;
  reorder_for_locality(sh, NodeOrdering::Hilbert);
  reorder_for_locality(again, NodeOrdering::Hilbert);
  EXPECT_EQ(sh.tets, again.tets);  // deterministic
  EXPECT_EQ(sh.node_input_id, again.node_input_id);
  EXPECT_LT(mean_span(sh) * 4, mean_span(before)) << mean_span(before) << " -> " << mean_span(sh);
  // Consecutive nodes are close in space: on the unit grid most steps are one edge.
  double step = 0;
  for (index_t i = 1; i < sh.num_nodes(); ++i) step += (sh.nodes.row(i) - sh.nodes.row(i - 1)).norm();
  EXPECT_LT(step / (sh.num_nodes() - 1), 1.5);
  std::vector<char> seen(static_cast<size_t>(sh.num_nodes()), 0);
  for (index_t i = 0; i < sh.num_nodes(); ++i) {
    const index_t in = sh.node_input_id[static_cast<size_t>(i)];
    ASSERT_GE(in, 0);
    seen[static_cast<size_t>(in)] = 1;
    EXPECT_EQ(sh.nodes.row(i), before.nodes.row(in));
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), sh.num_nodes());
  for (index_t e = 0; e < sh.num_tets(); ++e) {
    const index_t in = sh.tet_input_id[static_cast<size_t>(e)];
    for (int k = 0; k < 4; ++k) EXPECT_EQ(sh.node_input_id[static_cast<size_t>(sh.tets(e, k))], before.tets(in, k));
  }
  EXPECT_NEAR(total_tet_volume(sh), total_tet_volume(before), 1e-12);
  for (index_t e = 1; e < sh.num_tets(); ++e) EXPECT_LE(sh.tets.row(e - 1).minCoeff(), sh.tets.row(e).minCoeff());
}

struct RealMeshFacts {
  const char* file;
  index_t nodes, tets, surf_vertices, surf_triangles;
  double volume;  // raw units^3, from ../shared/data/README.md
};

// Printed in test names (ctest lists parameter values): the file name, not the bytes.
void PrintTo(const RealMeshFacts& f, std::ostream* os) { *os << f.file; }

class RealMesh : public ::testing::TestWithParam<RealMeshFacts> {};

TEST_P(RealMesh, LoadsWithKnownCountsAndSurfaceEnclosesTetVolume) {
  const RealMeshFacts f = GetParam();
  CF_REQUIRE_SHARED(path, f.file);
  TetMesh m = load_tet_mesh(path);
  EXPECT_EQ(m.num_nodes(), f.nodes);
  EXPECT_EQ(m.num_tets(), f.tets);
  for (index_t e = 0; e < m.num_tets(); ++e)
    ASSERT_GT(signed_tet_volume(m.nodes.row(m.tets(e, 0)), m.nodes.row(m.tets(e, 1)), m.nodes.row(m.tets(e, 2)),
                                m.nodes.row(m.tets(e, 3))),
              0.0)
        << "tet " << e;
  TetSurface s = extract_surface(m);  // also checks the file's triangle list
  EXPECT_EQ(s.surface.num_vertices(), f.surf_vertices);
  EXPECT_EQ(s.surface.num_faces(), f.surf_triangles);
  const double vt = total_tet_volume(m), vs = enclosed_volume(s.surface);
  EXPECT_NEAR(vs / vt, 1.0, 1e-12);
  EXPECT_NEAR(vt / f.volume, 1.0, 1e-4);
  // The same holds after normalisation and reordering, and the surface is the same set of
  // input-node triples.
  std::set<std::array<index_t, 3>> tri_before;
  for (index_t t = 0; t < s.surface.num_faces(); ++t) {
    std::array<index_t, 3> k;
    for (int c = 0; c < 3; ++c)
      k[static_cast<size_t>(c)] =
          m.node_input_id[static_cast<size_t>(s.surf_to_node[static_cast<size_t>(s.surface.F(t, c))].v)];
    std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
    tri_before.insert(k);
  }
  normalize_mesh(m);
  reorder_for_locality(m);
  TetSurface s2 = extract_surface(m);
  EXPECT_NEAR(enclosed_volume(s2.surface) / total_tet_volume(m), 1.0, 1e-12);
  std::set<std::array<index_t, 3>> tri_after;
  for (index_t t = 0; t < s2.surface.num_faces(); ++t) {
    std::array<index_t, 3> k;
    for (int c = 0; c < 3; ++c)
      k[static_cast<size_t>(c)] =
          m.node_input_id[static_cast<size_t>(s2.surf_to_node[static_cast<size_t>(s2.surface.F(t, c))].v)];
    std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());  // same orientation
    tri_after.insert(k);
  }
  EXPECT_EQ(tri_before, tri_after);
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealMesh,
                         ::testing::Values(RealMeshFacts{"dhcp_fetal_brain.mesh", 4204, 20204, 1431, 2858, 447786.0},
                                           RealMeshFacts{"sphere5.mesh", 6761, 35497, 2084, 4164, 2604.8}),
                         [](const auto& p) {
                           std::string n = p.param.file;
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace cf
