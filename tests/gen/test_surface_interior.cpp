// mesh_surface_interior: kept surfaces are reproduced exactly, remeshed ones approximately;
// real brain surfaces; bad surfaces are DataErrors of the documented kinds.
#include <cmath>

#include "host/core/error.hpp"
#include "host/gen/generate.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/surface_io.hpp"
#include "host/mesh/quality.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

// A small closed surface without shared data: the boundary of a coarse generated sphere.
SurfaceMesh sphere_surface() {
  EllipsoidSpec s;
  s.h = 0.2;
  s.threads = 1;
  SurfaceMesh surf = extract_surface(generate_ellipsoid(s)).surface;
  surf.source = "sphere surface";
  return surf;
}

// The tet mesh keeps the surface: same triangles (as vertex triples), input vertices first.
void expect_surface_kept(const SurfaceMesh& in, const TetMesh& m) {
  ASSERT_GE(m.num_nodes(), in.num_vertices());
  EXPECT_TRUE((m.nodes.topRows(in.num_vertices()).array() == in.V.array()).all())
      << "input vertices are the first nodes, in input order";
  const TetSurface out = extract_surface(m);
  EXPECT_EQ(out.surface.num_faces(), in.num_faces());
  EXPECT_EQ(out.surface.num_vertices(), in.num_vertices());
  // Same set of oriented triangles up to rotation (node ids == input vertex ids).
  auto canon = [](index_t a, index_t b, index_t c) {
    std::array<index_t, 3> t{a, b, c};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
  };
  std::vector<std::array<index_t, 3>> x, y;
  for (index_t f = 0; f < in.num_faces(); ++f) x.push_back(canon(in.F(f, 0), in.F(f, 1), in.F(f, 2)));
  for (index_t f = 0; f < out.surface.num_faces(); ++f)
    y.push_back(canon(out.surf_to_node[static_cast<size_t>(out.surface.F(f, 0))].v,
                      out.surf_to_node[static_cast<size_t>(out.surface.F(f, 1))].v,
                      out.surf_to_node[static_cast<size_t>(out.surface.F(f, 2))].v));
  std::sort(x.begin(), x.end());
  std::sort(y.begin(), y.end());
  EXPECT_EQ(x, y);
  EXPECT_NEAR(total_tet_volume(m), enclosed_volume(in), 1e-10 * enclosed_volume(in));
}

TEST(MeshSurfaceInterior, KeepsASphereSurfaceExactly) {
  const SurfaceMesh s = sphere_surface();
  for (int alg : {10, 1}) {
    SCOPED_TRACE(alg);
    const TetMesh m = mesh_surface_interior(s, 0.0, alg);
    expect_surface_kept(s, m);
    EXPECT_GT(m.num_nodes(), s.num_vertices()) << "interior nodes were added";
  }
}

TEST(MeshSurfaceInterior, DhcpFetalBrainSurfaceKept) {
  CF_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  const SurfaceMesh s = extract_surface(load_tet_mesh(path)).surface;
  ASSERT_EQ(s.num_vertices(), 1431);
  ASSERT_EQ(s.num_faces(), 2858);
  SurfaceMeshingOptions opt;
  opt.threads = 2;
  const TetMesh m = mesh_surface_interior(s, opt);
  expect_surface_kept(s, m);
  EXPECT_NEAR(total_tet_volume(m), 447786.0, 1.0);  // data/README.md
  EXPECT_EQ(compute_mesh_quality(m).num_inverted, 0);
}

TEST(MeshSurfaceInterior, DhcpFetalBrainRemeshedAtSize) {
  CF_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  const SurfaceMesh s = extract_surface(load_tet_mesh(path)).surface;
  SurfaceMeshingOptions opt;
  opt.h = 3.0;  // mm; the file's surface edges average ~5 mm
  opt.threads = 2;
  const TetMesh m = mesh_surface_interior(s, opt);
  const TetSurface out = extract_surface(m);
  EXPECT_EQ(check_closed_oriented_manifold(out.surface), "");
  EXPECT_EQ(count_components(out.surface), 1);
  EXPECT_GT(out.surface.num_faces(), s.num_faces());
  EXPECT_NEAR(mean_edge_length(out.surface), opt.h, 0.25 * opt.h);
  // New surface nodes lie on the input's triangles, so the volume changes only by the chordal
  // error of the remeshed surface.
  EXPECT_NEAR(total_tet_volume(m), enclosed_volume(s), 0.01 * enclosed_volume(s));
}

TEST(MeshSurfaceInterior, FerretSurfaceSelfIntersectsAndSaysSo) {
  // Measured: ferret_P0_smooth.off is a closed oriented genus-0 surface, but folds pass
  // through each other, e.g. near (-0.904, -0.163, -0.447) (edge 4621-4066 crosses triangle
  // 4107-4525-4751, 0-based). gmsh cannot mesh it; the error must say why and where (which
  // crossing HXT reports first varies from run to run).
  CF_REQUIRE_SHARED(path, "ferret_P0_smooth.off");
  const SurfaceMesh s = read_surface(path);
  ASSERT_EQ(s.num_vertices(), 27403);
  ASSERT_EQ(check_closed_oriented_manifold(s), "");
  try {
    mesh_surface_interior(s, 0.0);
    FAIL() << "no error for a self-intersecting surface";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "self-intersection") << e.what();
    const std::string msg = e.what();
    EXPECT_NE(msg.find("ferret_P0_smooth.off"), std::string::npos) << msg;
    EXPECT_NE(msg.find("intersect"), std::string::npos) << msg;
    EXPECT_NE(msg.find("intersect at point ("), std::string::npos) << msg;
  }
}

TEST(MeshSurfaceInterior, BadSurfacesAreDataErrors) {
  const SurfaceMesh good = sphere_surface();
  const auto expect_kind = [](const SurfaceMesh& s, const std::string& kind) {
    try {
      mesh_surface_interior(s, 0.0);
      ADD_FAILURE() << "no error, expected " << kind;
    } catch (const DataError& e) {
      EXPECT_EQ(e.kind(), kind) << e.what();
      EXPECT_NE(std::string(e.what()).find("sphere surface"), std::string::npos) << e.what();
    }
  };
  SurfaceMesh open = good;
  open.F.conservativeResize(open.F.rows() - 1, 3);  // drop one triangle: a hole
  expect_kind(open, "not-closed");
  SurfaceMesh range = good;
  range.F(3, 1) = range.num_vertices();
  expect_kind(range, "index-range");
  SurfaceMesh nan = good;
  nan.V(5, 2) = std::nan("");
  expect_kind(nan, "nan-coordinate");
  SurfaceMesh tiny = good;
  tiny.F.conservativeResize(2, 3);
  expect_kind(tiny, "empty");
}

// An inward surface and two separate surfaces are named as such before gmsh runs (gmsh would
// report a self-intersection for both).
TEST(MeshSurfaceInterior, InwardAndSeveralComponentsAreNamed) {
  const SurfaceMesh good = sphere_surface();
  const auto expect_kind = [](const SurfaceMesh& s, const std::string& kind, const std::string& fragment) {
    try {
      mesh_surface_interior(s, 0.0);
      ADD_FAILURE() << "no error, expected " << kind;
    } catch (const DataError& e) {
      EXPECT_EQ(e.kind(), kind) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find("intersect"), std::string::npos) << e.what();
    }
  };
  SurfaceMesh inward = good;
  for (index_t f = 0; f < inward.num_faces(); ++f) std::swap(inward.F(f, 1), inward.F(f, 2));
  expect_kind(inward, "inward-oriented", "oriented inward");
  SurfaceMesh two = good;
  const index_t nv = good.num_vertices(), nf = good.num_faces();
  two.V.conservativeResize(2 * nv, 3);
  two.F.conservativeResize(2 * nf, 3);
  for (index_t v = 0; v < nv; ++v) two.V.row(nv + v) = good.V.row(v) + Eigen::RowVector3d(5, 0, 0);
  for (index_t f = 0; f < nf; ++f) two.F.row(nf + f) = good.F.row(f).array() + nv;
  expect_kind(two, "components", "2 separate connected components");
}

}  // namespace
}  // namespace cf
