// generate_ellipsoid: geometry (volume, nodes on the analytic surface), validity (positive tets,
// closed surface, no unused nodes), grading, determinism, and spec checking.
#include <omp.h>

#include <cmath>
#include <numbers>

#include "host/core/error.hpp"
#include "host/gen/generate.hpp"
#include "host/mesh/quality.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

double ellipsoid_volume(const EllipsoidSpec& s) { return 4.0 / 3.0 * std::numbers::pi * s.a * s.b * s.c; }

// x^2/a^2 + y^2/b^2 + z^2/c^2 at a node (1 on the analytic surface).
double rho2(const EllipsoidSpec& s, const TetMesh& m, index_t i) {
  const double x = m.nodes(i, 0) / s.a, y = m.nodes(i, 1) / s.b, z = m.nodes(i, 2) / s.c;
  return x * x + y * y + z * z;
}

// Checks every invariant a generated ellipsoid must satisfy; returns its surface.
TetSurface check_valid_ellipsoid(const EllipsoidSpec& s, const TetMesh& m) {
  EXPECT_GT(m.num_tets(), 0);
  for (index_t e = 0; e < m.num_tets(); ++e) {
    const auto x = [&](int k) -> Eigen::Vector3d { return m.nodes.row(m.tets(e, k)).transpose(); };
    EXPECT_GT(signed_tet_volume(x(0), x(1), x(2), x(3)), 0) << "tet " << e;
  }
  std::vector<char> used(static_cast<size_t>(m.num_nodes()), 0);
  for (index_t e = 0; e < m.num_tets(); ++e)
    for (int k = 0; k < 4; ++k) used[static_cast<size_t>(m.tets(e, k))] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0) << "unused nodes";
  EXPECT_EQ(static_cast<index_t>(m.tet_domain.size()), m.num_tets());
  EXPECT_EQ(static_cast<index_t>(m.node_input_id.size()), m.num_nodes());

  TetSurface surf = extract_surface(m);
  EXPECT_EQ(check_closed_oriented_manifold(surf.surface), "");
  EXPECT_EQ(count_components(surf.surface), 1);
  // Euler characteristic of a sphere.
  const index_t nv = surf.surface.num_vertices(), nf = surf.surface.num_faces();
  EXPECT_EQ(nv - nf * 3 / 2 + nf, 2);
  // Boundary nodes on the analytic ellipsoid, interior nodes strictly inside.
  std::vector<char> on_surface(static_cast<size_t>(m.num_nodes()), 0);
  for (NodeId n : surf.surf_to_node) on_surface[static_cast<size_t>(n.v)] = 1;
  double max_dev = 0;
  for (index_t i = 0; i < m.num_nodes(); ++i) {
    if (on_surface[static_cast<size_t>(i)])
      max_dev = std::max(max_dev, std::abs(std::sqrt(rho2(s, m, i)) - 1.0));
    else
      EXPECT_LT(rho2(s, m, i), 1.0) << "interior node " << i;
  }
  EXPECT_LT(max_dev, 1e-6);
  // Divergence-theorem volume of the surface == sum of tet volumes.
  EXPECT_NEAR(enclosed_volume(surf.surface), total_tet_volume(m), 1e-12 * total_tet_volume(m));
  return surf;
}

TEST(GenerateEllipsoid, UnitSphereVolumeWithinOnePercent) {
  EllipsoidSpec s;
  s.h = 0.05;
  s.threads = 2;
  const TetMesh m = generate_ellipsoid(s);
  const TetSurface surf = check_valid_ellipsoid(s, m);
  const double v = total_tet_volume(m);
  // An inscribed polyhedron: slightly smaller than the ball.
  EXPECT_LT(v, ellipsoid_volume(s));
  EXPECT_NEAR(v, ellipsoid_volume(s), 0.01 * ellipsoid_volume(s));
  // Surface triangles of the requested size.
  EXPECT_NEAR(mean_edge_length(surf.surface), s.h, 0.2 * s.h);
  const MeshQuality q = compute_mesh_quality(m);
  EXPECT_EQ(q.num_inverted, 0);
  EXPECT_GT(q.min_radius_ratio, 0.0);
  EXPECT_GT(q.mean_radius_ratio, 0.7);  // gmsh-optimised meshes average ~0.9
  EXPECT_NE(m.source.find("ellipsoid"), std::string::npos);
}

// gmsh sets the process's OpenMP thread count from General.NumThreads; generation must hand
// the caller's count back (it once left every later simulation of `cortexfold study` on one
// thread).
TEST(GenerateEllipsoid, LeavesTheCallersOpenMpThreadCountUnchanged) {
  const int before = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(3);
    EllipsoidSpec s;
    s.h = 0.2;
    s.threads = threads;
    generate_ellipsoid(s);
    EXPECT_EQ(omp_get_max_threads(), 3) << "after generating with " << threads << " gmsh thread(s)";
  }
  omp_set_num_threads(before);
}

TEST(GenerateEllipsoid, TriaxialNodesOnSurfaceAndVolume) {
  EllipsoidSpec s;
  s.a = 1.0;
  s.b = 0.8;
  s.c = 0.6;
  s.h = 0.06;
  s.threads = 2;
  const TetMesh m = generate_ellipsoid(s);
  check_valid_ellipsoid(s, m);
  EXPECT_NEAR(total_tet_volume(m), ellipsoid_volume(s), 0.01 * ellipsoid_volume(s));
  // Extent along each axis equals the semi-axis (the poles of each axis are on the mesh to
  // within one surface triangle's sagitta, h^2/(8 r_min) with r_min = c^2/a).
  for (int k = 0; k < 3; ++k) {
    const double semi = k == 0 ? s.a : k == 1 ? s.b : s.c;
    EXPECT_LE(m.nodes.col(k).maxCoeff(), semi + 1e-9);
    EXPECT_GE(m.nodes.col(k).maxCoeff(), semi - s.h * s.h / (8 * 0.36) - 1e-9);
  }
}

TEST(GenerateEllipsoid, GradedHasFewerTetsSameSurfaceSizeAndCoarseCore) {
  EllipsoidSpec u;
  u.a = 1.0;
  u.b = 0.8;
  u.c = 0.65;
  u.h = 0.06;
  u.threads = 2;
  EllipsoidSpec g = u;
  g.h_core = 0.18;
  g.fine_depth = 0.1;
  g.grade_width = 0.15;
  const TetMesh mu = generate_ellipsoid(u);
  const TetMesh mg = generate_ellipsoid(g);
  const TetSurface su = check_valid_ellipsoid(u, mu);
  const TetSurface sg = check_valid_ellipsoid(g, mg);
  EXPECT_LT(mg.num_tets(), 0.7 * mu.num_tets()) << "graded " << mg.num_tets() << " uniform " << mu.num_tets();
  EXPECT_NEAR(mean_edge_length(su.surface), u.h, 0.2 * u.h);
  EXPECT_NEAR(mean_edge_length(sg.surface), g.h, 0.2 * g.h);
  EXPECT_NEAR(total_tet_volume(mg), ellipsoid_volume(g), 0.01 * ellipsoid_volume(g));
  // Tets whose centroid has rho < 0.3 lie deeper than (1 - 0.3) c = 0.455 > fine_depth +
  // grade_width = 0.25, where the target size is h_core = 3 h.
  const auto deep_mean_edge = [](const EllipsoidSpec& s, const TetMesh& m) {
    const std::vector<TetQuality> q = tet_quality_for_tets(m);
    double sum = 0;
    int n = 0;
    for (index_t e = 0; e < m.num_tets(); ++e) {
      Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
      for (int k = 0; k < 4; ++k) c += m.nodes.row(m.tets(e, k)) / 4.0;
      const double r = std::sqrt(c(0) * c(0) / (s.a * s.a) + c(1) * c(1) / (s.b * s.b) + c(2) * c(2) / (s.c * s.c));
      if (r < 0.3) {
        sum += q[static_cast<size_t>(e)].mean_edge;
        ++n;
      }
    }
    EXPECT_GT(n, 0);
    return sum / n;
  };
  EXPECT_GT(deep_mean_edge(g, mg), 2.0 * g.h);
  EXPECT_LT(deep_mean_edge(u, mu), 1.5 * u.h);
}

// gmsh 4.8.4 measured: Delaunay (algorithm 1) repeats itself within one process; HXT does not
// (a second HXT call in the same process gives a different mesh, even at one thread; the first
// call of a fresh process is reproducible, which the CLI test below checks).
TEST(GenerateEllipsoid, DelaunayIsDeterministicWithinAProcess) {
  EllipsoidSpec s;
  s.a = 1.0;
  s.b = 0.8;
  s.c = 0.6;
  s.h = 0.1;
  s.threads = 1;
  s.algorithm3d = 1;
  const TetMesh m1 = generate_ellipsoid(s);
  const TetMesh m2 = generate_ellipsoid(s);
  ASSERT_EQ(m1.num_nodes(), m2.num_nodes());
  ASSERT_EQ(m1.num_tets(), m2.num_tets());
  EXPECT_TRUE((m1.nodes.array() == m2.nodes.array()).all());
  EXPECT_TRUE((m1.tets.array() == m2.tets.array()).all());
}

TEST(GenerateEllipsoid, HxtTwoThreadsGivesCrackFreeMeshesRepeatedly) {
  // Regression for the HXT duplicate-node defect merged in take_tets_from_gmsh: every run must
  // give a closed single-component boundary equal to gmsh's surface mesh.
  EllipsoidSpec s;
  s.h = 0.1;
  s.threads = 2;
  for (int rep = 0; rep < 3; ++rep) {
    const TetMesh m = generate_ellipsoid(s);
    check_valid_ellipsoid(s, m);
  }
}

TEST(GenerateEllipsoid, DelaunayAlgorithmAlsoWorks) {
  EllipsoidSpec s;
  s.h = 0.15;
  s.algorithm3d = 1;
  s.threads = 1;
  const TetMesh m = generate_ellipsoid(s);
  check_valid_ellipsoid(s, m);
  EXPECT_NEAR(total_tet_volume(m), ellipsoid_volume(s), 0.03 * ellipsoid_volume(s));
  EXPECT_NE(m.source.find("algorithm3d=1"), std::string::npos);
}

TEST(GenerateEllipsoid, BadSpecsAreUsageErrorsNamingTheField) {
  const auto expect_usage = [](EllipsoidSpec s, const std::string& word) {
    try {
      generate_ellipsoid(s);
      ADD_FAILURE() << "no error for " << word;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  EllipsoidSpec s;
  s.b = -1;
  expect_usage(s, "semi-axis b");
  s = {};
  s.c = std::nan("");
  expect_usage(s, "semi-axis c");
  s = {};
  s.h = 0;
  expect_usage(s, "element size h");
  s = {};
  s.c = 0.1;
  s.h = 0.2;
  expect_usage(s, "larger than the smallest semi-axis");
  s = {};
  s.algorithm3d = 5;
  expect_usage(s, "unknown 3-D algorithm 5");
  s = {};
  s.h_core = 0.2;
  s.grade_width = 0;
  expect_usage(s, "grade_width");
  s = {};
  s.threads = -1;
  expect_usage(s, "threads");
}

// The up-front size estimate (cortexfold mesh refuses from it) stays below the real count (so
// no mesh that fits is refused) and within a factor 1.6 of it, uniform and graded.
TEST(GenerateEllipsoid, SizeEstimateIsALowerBoundWithinAFactorOfTheRealCount) {
  EllipsoidSpec u;
  u.a = 1.0;
  u.b = 0.8;
  u.c = 0.65;
  u.h = 0.08;
  u.threads = 1;
  EllipsoidSpec g = u;
  g.h = 0.06;
  g.h_core = 0.18;
  g.fine_depth = 0.1;
  g.grade_width = 0.15;
  for (const EllipsoidSpec& s : {u, g}) {
    const MeshSizeEstimate e = estimate_ellipsoid_mesh(s);
    const double real = static_cast<double>(generate_ellipsoid(s).num_tets());
    EXPECT_LE(e.tets, real) << "h " << s.h << " h_core " << s.h_core;
    EXPECT_GE(e.tets, real / 1.6) << "h " << s.h << " h_core " << s.h_core;
    EXPECT_NEAR(e.bytes, kMeshBytesPerTet * e.tets, 1e-9 * e.bytes);
  }
  // Uniform: V / h^3 scaling; graded below uniform at the same surface size.
  EllipsoidSpec gu = g;
  gu.h_core = 0;
  EXPECT_LT(estimate_ellipsoid_mesh(g).tets, 0.7 * estimate_ellipsoid_mesh(gu).tets);
  EXPECT_NEAR(estimate_ellipsoid_mesh(gu).effective_volume, 4.0 / 3.0 * std::numbers::pi * 0.52, 1e-12);
  // The request: 1e10-ish tets at h = 0.001.
  EllipsoidSpec tiny = u;
  tiny.h = 0.001;
  EXPECT_GT(estimate_ellipsoid_mesh(tiny).tets, 5e9);
  const MeshSizeEstimate se = estimate_surface_mesh(2.0, 10.0, 0.1);
  EXPECT_DOUBLE_EQ(se.tets, kTetsPerSizeCubed * 2.0 / 1e-3);
}

}  // namespace
}  // namespace cf
