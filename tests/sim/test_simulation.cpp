// Host-side setup (depth, nearest surface vertex, normals, core mask) and the run driver.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>

#include "host/core/error.hpp"
#include "host/io/mesh_io.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/reorder.hpp"
#include "host/sim/simulation.hpp"
#include "sim/cube_mesh.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

// test::kuhn_cube, validated as a file's mesh would be (nothing left to reorient).
TetMesh cube_mesh(int n) {
  TetMesh m = test::kuhn_cube(n);
  m.source = "cube_mesh";
  validate_tet_mesh(m);
  return m;
}

TEST(SimSetup, DepthIsDistanceToTheBoxSurface) {
  const TetMesh m = cube_mesh(6);
  const TetSurface s = extract_surface(m);
  for (bool exact : {false, true}) {
    std::vector<SurfVertId> near;
    const auto d = depth_to_surface_for_nodes(m.nodes, s, exact, &near);
    for (index_t i = 0; i < m.num_nodes(); ++i) {
      const double expect = 1.0 - m.nodes.row(i).cwiseAbs().maxCoeff();
      EXPECT_NEAR(d[i], expect, 1e-12) << "node " << i;
      EXPECT_NEAR((s.surface.V.row(near[i].v) - m.nodes.row(i)).norm(), expect, 1e-12);
    }
  }
}

TEST(SimSetup, ExactDepthIsBelowVertexDepthOffGrid) {
  TetMesh m = cube_mesh(4);
  // move interior nodes off the grid: the nearest surface point is then inside a triangle
  for (index_t i = 0; i < m.num_nodes(); ++i)
    if (m.nodes.row(i).cwiseAbs().maxCoeff() < 0.99) m.nodes.row(i) += Eigen::RowVector3d(0.07, -0.05, 0.03);
  const TetSurface s = extract_surface(m);
  const auto dv = depth_to_surface_for_nodes(m.nodes, s, false, nullptr);
  const auto de = depth_to_surface_for_nodes(m.nodes, s, true, nullptr);
  int strictly = 0;
  for (index_t i = 0; i < m.num_nodes(); ++i) {
    const double expect = 1.0 - m.nodes.row(i).cwiseAbs().maxCoeff();
    EXPECT_NEAR(de[i], expect, 1e-12);
    EXPECT_LE(de[i], dv[i] + 1e-15);
    strictly += de[i] < dv[i] - 1e-6;
  }
  EXPECT_GT(strictly, 0);
}

TEST(SimSetup, SolverMeshCarriesNormalsOfTheNearestSurfaceVertexAndCoreMask) {
  const TetMesh m = cube_mesh(4);
  const TetSurface s = extract_surface(m);
  SimConfig cfg;
  SimSetupInfo info;
  const SolverMesh sm = build_solver_mesh(m, s, cfg, &info);
  ASSERT_EQ(sm.node_normal.size(), 3u * m.num_nodes());
  // node at the centre of the +x face: normal (1, 0, 0)
  for (index_t i = 0; i < m.num_nodes(); ++i) {
    const Eigen::RowVector3d x = m.nodes.row(i);
    if (std::abs(x(0) - 1) < 1e-12 && std::abs(x(1)) < 1e-12 && std::abs(x(2)) < 1e-12) {
      EXPECT_NEAR(sm.node_normal[3 * i], 1.0, 1e-12);
    }
    EXPECT_DOUBLE_EQ(sm.gr[i], cfg.core.gr(x(0), x(1), x(2)));
  }
  EXPECT_GT(info.core_nodes, 0);  // the cube's centre is in the core
  EXPECT_EQ(sm.surf_to_node.size(), s.surf_to_node.size());
}

TEST(Simulation, BlowUpRaisesNumericalErrorNamingTheStep) {
  const TetMesh m = cube_mesh(3);
  SimConfig cfg;
  cfg.solver.a = 2.0 / 3;
  cfg.solver.dt = 0.3;  // hopeless
  cfg.solver.growth.H0 = 0.3;
  Simulation sim(m, cfg);
  EXPECT_TRUE(sim.setup_info().dt_above_stable);
  try {
    sim.step(200);
    FAIL() << "no blow-up detected";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("step "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("dt_factor"), std::string::npos) << e.what();
  }
}

TEST(Simulation, RealBrainMeshRunsFiniteAndDeterministic) {
  CF_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  TetMesh m = load_tet_mesh(path);
  normalize_mesh(m);
  reorder_for_locality(m);
  SimConfig cfg;
  cfg.solver.block_size = 1024;
  cfg.solver.min_tets_per_thread = 0;  // really run 2 threads on this 20k-tet mesh
  std::vector<double> x1;
  for (int threads : {1, 2}) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    Simulation sim(m, cfg);
    sim.step(40);
    omp_set_num_threads(saved);
    EXPECT_EQ(sim.inverted_count(), 0);
    EXPECT_GT(sim.solver().schedule().num_colours(), 1);
    const auto& x = sim.solver().x();
    for (double v : x) ASSERT_TRUE(std::isfinite(v));
    EXPECT_TRUE(std::isfinite(sim.elastic_energy()));
    if (threads == 1)
      x1 = x;
    else
      EXPECT_EQ(std::memcmp(x1.data(), x.data(), x.size() * sizeof(double)), 0);
    EXPECT_TRUE(sim.setup_info().a_estimated);
    EXPECT_NEAR(sim.dt(), 0.05 * sim.setup_info().a * std::sqrt(0.01 / 5), 1e-15);
    EXPECT_NEAR(sim.time(), 40 * sim.dt(), 1e-13);
  }
}

}  // namespace
}  // namespace cf
