// The shared real files load with their documented counts and orientation facts
// (../shared/data/README.md). Skipped when ../shared is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "host/core/error.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/surface_io.hpp"
#include "host/mesh/mesh_source_info.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "io_test_paths.hpp"

namespace cf {
namespace {

real_t min_tet_volume(const TetMesh& m) {
  real_t vmin = INFINITY;
  for (index_t t = 0; t < m.num_tets(); ++t) {
    vmin =
        std::min(vmin, signed_tet_volume(m.nodes.row(m.tets(t, 0)).transpose(), m.nodes.row(m.tets(t, 1)).transpose(),
                                         m.nodes.row(m.tets(t, 2)).transpose(), m.nodes.row(m.tets(t, 3)).transpose()));
  }
  return vmin;
}

TEST(RealFiles, DhcpLoadsWithExactCountsAndAllTetsReoriented) {
  CF_IO_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  EXPECT_EQ(detect_mesh_format(path), MeshFormat::Netgen);
  TetMesh m = read_tet_mesh(path);
  ASSERT_EQ(m.num_nodes(), 4204);
  ASSERT_EQ(m.num_tets(), 20204);
  ASSERT_EQ(m.file_triangles.rows(), 2858);
  const ValidateReport rep = validate_tet_mesh(m);
  EXPECT_EQ(rep.reoriented, 20204);  // every tet is negative in file order
  EXPECT_GT(min_tet_volume(m), 0.0);
  // First node as written in the file: " 17.418960 19.623090 -4.913494".
  EXPECT_EQ(m.nodes(0, 0), 17.418960);
  EXPECT_EQ(m.nodes(0, 2), -4.913494);
  EXPECT_EQ(m.node_input_id[4203], 4203);
}

TEST(RealFiles, DhcpWithoutOrientationFixingIsRejectedNamingTheFirstTet) {
  CF_IO_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  ValidateOptions opt;
  opt.fix_orientation = false;
  try {
    (void)load_tet_mesh(path, opt);
    FAIL() << "expected inverted-tet";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "inverted-tet");
    // Tet 1 is on line nn + 3 = 4207 (count line, 4204 nodes, count line).
    EXPECT_NE(std::string(e.what()).find(path + ":4207: tet 1 "), std::string::npos) << e.what();
  }
}

TEST(RealFiles, Sphere5CrlfLoadsAndItsSliverPassesTheDefaultThreshold) {
  CF_IO_REQUIRE_SHARED(path, "sphere5.mesh");
  TetMesh m = read_tet_mesh(path);
  ASSERT_EQ(m.num_nodes(), 6761);
  ASSERT_EQ(m.num_tets(), 35497);
  ASSERT_EQ(m.file_triangles.rows(), 4164);
  const ValidateReport rep = validate_tet_mesh(m);
  EXPECT_EQ(rep.reoriented, 35497);
  // The sliver: the smallest |V| relative to the mean is tet 35489 (1-based) at 6.54e-4 of
  // the mean, far above rel_min_volume = 1e-10.
  real_t mean = 0;
  std::vector<real_t> v(static_cast<std::size_t>(m.num_tets()));
  for (index_t t = 0; t < m.num_tets(); ++t) {
    v[static_cast<std::size_t>(t)] =
        signed_tet_volume(m.nodes.row(m.tets(t, 0)).transpose(), m.nodes.row(m.tets(t, 1)).transpose(),
                          m.nodes.row(m.tets(t, 2)).transpose(), m.nodes.row(m.tets(t, 3)).transpose());
    mean += v[static_cast<std::size_t>(t)];
  }
  mean /= m.num_tets();
  const auto it = std::min_element(v.begin(), v.end());
  EXPECT_EQ(it - v.begin(), 35488);
  EXPECT_NEAR(*it / mean, 6.5404e-4, 1e-7);
  EXPECT_GT(*it / mean, ValidateOptions{}.rel_min_volume * 1e6);
  // A threshold above the sliver rejects it, naming tet 35489 and its CRLF file line.
  ValidateOptions strict;
  strict.rel_min_volume = 1e-3;
  try {
    (void)load_tet_mesh(path, strict);
    FAIL() << "expected degenerate-tet";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "degenerate-tet");
    // line = 1 (count) + 6761 nodes + 1 (count) + 35489.
    EXPECT_NE(std::string(e.what()).find(path + ":42252: tet 35489 "), std::string::npos) << e.what();
  }
}

TEST(RealFiles, FerretOffLoads) {
  CF_IO_REQUIRE_SHARED(path, "ferret_P0_smooth.off");
  const SurfaceMesh s = read_surface(path);
  EXPECT_EQ(s.num_vertices(), 27403);
  EXPECT_EQ(s.num_faces(), 54802);
  EXPECT_EQ(check_closed_oriented_manifold(s), "");
}

TEST(RealFiles, RhGiftiIsColumnMajorAndReadsAsAClosedManifold) {
  CF_IO_REQUIRE_SHARED(path, "rh.gii");
  const SurfaceMesh s = read_surface(path);
  EXPECT_EQ(s.num_vertices(), 40962);
  EXPECT_EQ(s.num_faces(), 81920);
  // rh.gii declares ArrayIndexingOrder="ColumnMajorOrder"; only read that way is every edge
  // in exactly two triangles (read row-major, 13653 edges are in three).
  EXPECT_EQ(check_closed_oriented_manifold(s), "");
  // First triangle and first vertex as nibabel reads them.
  EXPECT_EQ(s.F(0, 0), 10244);
  EXPECT_EQ(s.F(0, 1), 10242);
  EXPECT_EQ(s.F(0, 2), 10243);
  EXPECT_NEAR(s.V(0, 0), 176.64572, 1e-4);
  EXPECT_NEAR(s.V(0, 1), 163.1296, 1e-4);
  EXPECT_NEAR(s.V(0, 2), 104.887794, 1e-4);
}

TEST(RealFiles, VolumeMeshAsSurfaceMatchesTheFileTriangles) {
  CF_IO_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  const SurfaceMesh s = read_surface(path);
  EXPECT_EQ(s.num_faces(), 2858);
  EXPECT_EQ(s.num_vertices(), 1431);
  const TetMesh m = load_tet_mesh(path);
  EXPECT_NEAR(enclosed_volume(s), total_tet_volume(m), 1e-9 * total_tet_volume(m));
  EXPECT_NEAR(total_tet_volume(m), 447786, 1.0);
}

}  // namespace
}  // namespace cf
