// Valid-but-odd files (tests/data/good/) load with their exact counts and values: CRLF line
// ends, 12-character tokens, blank lines, inverted tets (fixed), two components, Medit with
// skipped sections and an interface triangle, gmsh-written v2.2/v4.1 files of one mesh,
// sparse gmsh 4.1 tags, VTK-style base64, STL/PLY/OFF/GIFTI variants (nibabel-written gzip).
#include <gtest/gtest.h>

#include <cstdlib>

#include "host/core/error.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/surface_formats.hpp"
#include "host/io/surface_io.hpp"
#include "host/mesh/mesh_source_info.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "io_test_paths.hpp"

namespace cf {
namespace {

std::string good(const std::string& name) { return (test::io_test_data_dir() / "good" / name).string(); }

void expect_all_tets_positive(const TetMesh& m) {
  for (index_t t = 0; t < m.num_tets(); ++t) {
    EXPECT_GT(signed_tet_volume(m.nodes.row(m.tets(t, 0)).transpose(), m.nodes.row(m.tets(t, 1)).transpose(),
                                m.nodes.row(m.tets(t, 2)).transpose(), m.nodes.row(m.tets(t, 3)).transpose()),
              0.0)
        << "tet " << t;
  }
}

TEST(GoodFiles, NetgenCrlfAndBlankLinesReadLikeLf) {
  for (const char* f : {"netgen_crlf.mesh", "netgen_blank_lines.mesh"}) {
    SCOPED_TRACE(f);
    TetMesh m = read_tet_mesh(good(f));
    EXPECT_EQ(detect_mesh_format(good(f)), MeshFormat::Netgen);
    ASSERT_EQ(m.num_nodes(), 5);
    ASSERT_EQ(m.num_tets(), 2);
    ASSERT_EQ(m.file_triangles.rows(), 6);
    EXPECT_EQ(m.nodes(4, 0), 0.3);
    EXPECT_EQ(m.nodes(4, 2), -1.0);
    EXPECT_EQ(m.tet_domain, (std::vector<int>{1, 2}));
    EXPECT_EQ(validate_tet_mesh(m).reoriented, 0);
    EXPECT_EQ(extract_surface(m).surface.num_faces(), 6);
  }
}

TEST(GoodFiles, TwelveCharacterTokensParseExactly) {
  const TetMesh m = load_tet_mesh(good("netgen_long_tokens.mesh"));
  ASSERT_EQ(m.num_nodes(), 4);
  EXPECT_EQ(m.nodes(0, 0), -10.08592134);
  EXPECT_EQ(m.nodes(0, 1), 0.0000000001);
  EXPECT_EQ(m.nodes(0, 2), 12.345678901);
  EXPECT_EQ(m.nodes(1, 0), 1.0000000001);
  EXPECT_EQ(m.nodes(1, 1), -0.000000001);
  EXPECT_EQ(m.nodes(3, 2), 13.345678901);
}

TEST(GoodFiles, InvertedTetsAreFixedAndCounted) {
  TetMesh m = read_tet_mesh(good("netgen_inverted.mesh"));
  EXPECT_EQ(m.tets(0, 2), 3);  // file order (1 2 4 3), 0-based
  EXPECT_EQ(m.tets(0, 3), 2);
  const ValidateReport rep = validate_tet_mesh(m);
  EXPECT_EQ(rep.reoriented, 2);
  EXPECT_EQ(m.tets(0, 2), 2);  // last two swapped
  EXPECT_EQ(m.tets(0, 3), 3);
  expect_all_tets_positive(m);
  const TetSurface s = extract_surface(m);
  EXPECT_NEAR(enclosed_volume(s.surface), total_tet_volume(m), 1e-15);
  EXPECT_NEAR(total_tet_volume(m), 1.0 / 6 + 1.0 / 6, 1e-15);
}

TEST(GoodFiles, TwoComponentsLoadAndTheSurfaceHasTwoComponents) {
  const TetMesh m = load_tet_mesh(good("netgen_two_components.mesh"));
  EXPECT_EQ(m.num_tets(), 2);
  const SurfaceMesh s = read_surface(good("netgen_two_components.mesh"));
  EXPECT_EQ(s.num_faces(), 8);
  EXPECT_EQ(count_components(s), 2);
}

TEST(GoodFiles, MeditWithSkippedSectionsAndAnInterfaceTriangle) {
  const std::string p = good("medit_two_domains.mesh");
  EXPECT_EQ(detect_mesh_format(p), MeshFormat::Medit);
  TetMesh m = load_tet_mesh(p);
  ASSERT_EQ(m.num_nodes(), 5);
  ASSERT_EQ(m.num_tets(), 2);
  EXPECT_EQ(m.tet_domain, (std::vector<int>{1, 2}));
  EXPECT_EQ(m.file_triangles.rows(), 6);  // 7 listed, the interface (1 2 3) dropped
  EXPECT_EQ(extract_surface(m).surface.num_faces(), 6);
}

TEST(GoodFiles, GmshWrittenV22AndV41OfOneMeshAgree) {
  // Written by gmsh 4.8.4 from a unit box (OpenCASCADE, -clmax 2): 14 nodes, 24 tets,
  // 24 boundary triangles, physical volume 7.
  TetMesh a = load_tet_mesh(good("gmsh_box_v22.msh"));
  TetMesh b = load_tet_mesh(good("gmsh_box_v41.msh"));
  ASSERT_EQ(a.num_nodes(), 14);
  ASSERT_EQ(a.num_tets(), 24);
  EXPECT_EQ(a.file_triangles.rows(), 24);
  ASSERT_EQ(b.num_nodes(), 14);
  ASSERT_EQ(b.num_tets(), 24);
  EXPECT_EQ(b.file_triangles.rows(), 24);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.tets, b.tets);
  EXPECT_EQ(a.tet_domain, std::vector<int>(24, 7));  // v2: physical tag
  EXPECT_NEAR(total_tet_volume(a), 1.0, 1e-12);
  EXPECT_NEAR(enclosed_volume(extract_surface(b).surface), 1.0, 1e-12);
}

TEST(GoodFiles, Gmsh41SparseTagsParametricNodesAndIgnoredElements) {
  TetMesh m = load_tet_mesh(good("gmsh41_sparse_tags.msh"));
  ASSERT_EQ(m.num_nodes(), 5);
  ASSERT_EQ(m.num_tets(), 2);
  EXPECT_EQ(m.tets(0, 3), 3);  // node tag 400 -> position 3
  EXPECT_EQ(m.tets(1, 3), 4);  // node tag 500 -> position 4
  EXPECT_EQ(m.nodes(4, 0), 0.3);
  EXPECT_EQ(m.tet_domain, (std::vector<int>{5, 5}));  // v4: entity tag
}

TEST(GoodFiles, VtkStyleBase64VtuWithMixedCells) {
  TetMesh m = load_tet_mesh(good("vtu_vtk_style_base64.vtu"));
  ASSERT_EQ(m.num_nodes(), 5);
  ASSERT_EQ(m.num_tets(), 2);  // the VTK_VERTEX cell is ignored
  EXPECT_EQ(m.nodes(4, 0), static_cast<double>(0.3f));
  EXPECT_EQ(m.tet_domain, (std::vector<int>{3, 4}));
  EXPECT_EQ(m.tets(1, 3), 4);
}

TEST(GoodFiles, OneStreamBase64WithAFiveByteTypesArray) {
  // VTK-style single base64 stream; the UInt8 types array is 4 + 1 bytes, whose padded first
  // group must not be mistaken for a separately encoded header.
  const TetMesh m = load_tet_mesh(good("vtu_one_cell_one_stream.vtu"));
  EXPECT_EQ(m.num_nodes(), 4);
  EXPECT_EQ(m.num_tets(), 1);
  EXPECT_EQ(m.nodes(3, 2), 1.0);
}

TEST(GoodFiles, StlAsciiAndBinaryWithSolidHeaderWeldToFourVertices) {
  for (const char* f : {"stl_ascii_tet.stl", "stl_binary_solid_header.stl"}) {
    SCOPED_TRACE(f);
    const SurfaceMesh s = read_surface(good(f));
    EXPECT_EQ(s.num_vertices(), 4);
    EXPECT_EQ(s.num_faces(), 4);
    EXPECT_EQ(check_closed_oriented_manifold(s), "");
    EXPECT_NEAR(enclosed_volume(s), 1.0 / 6, 1e-15);
  }
}

TEST(GoodFiles, OffPlyVariants) {
  const SurfaceMesh off = read_surface(good("off_comments.off"));
  EXPECT_EQ(off.num_vertices(), 4);
  EXPECT_EQ(off.num_faces(), 4);
  std::vector<SurfaceTexture> props;
  const SurfaceMesh pa = read_ply(good("ply_ascii_extra.ply"), &props);
  EXPECT_EQ(pa.num_vertices(), 4);
  EXPECT_EQ(pa.num_faces(), 4);
  ASSERT_EQ(props.size(), 1u);
  EXPECT_EQ(props[0].name, "curvature");
  EXPECT_EQ(props[0].values, (std::vector<double>{0.5, -0.25, 1, 2}));
  const SurfaceMesh pb = read_surface(good("ply_binary_big_endian.ply"));
  EXPECT_EQ(pb.V, off.V);
  EXPECT_EQ(pb.F, off.F);
  EXPECT_EQ(pa.F, off.F);
  EXPECT_NEAR(enclosed_volume(pb), 1.0 / 6, 1e-15);
}

TEST(GoodFiles, NibabelGzipAndAsciiGifti) {
  const SurfaceMesh g = read_surface(good("gifti_nibabel_gzip.surf.gii"));
  const SurfaceMesh a = read_surface(good("gifti_nibabel_ascii.surf.gii"));
  ASSERT_EQ(g.num_vertices(), 4);
  ASSERT_EQ(g.num_faces(), 4);
  EXPECT_EQ(g.V(1, 0), 1.75);  // 1 * 1.5 + 0.25
  EXPECT_EQ(g.V(0, 0), 0.25);
  EXPECT_EQ(g.V, a.V);
  EXPECT_EQ(g.F, a.F);
  EXPECT_EQ(check_closed_oriented_manifold(g), "");
  const auto tex = read_gifti_textures(good("gifti_nibabel_gzip.shape.gii"));
  ASSERT_EQ(tex.size(), 1u);
  EXPECT_EQ(tex[0].name, "sulc");
  EXPECT_EQ(tex[0].values, (std::vector<double>{0.5, -1, 2, 3}));
}

TEST(GoodFiles, CrlfVariantsReadLikeTheirLfOriginals) {
  const TetMesh g = load_tet_mesh(good("gmsh_box_v41.msh"));
  const TetMesh gc = load_tet_mesh(good("gmsh_box_v41_crlf.msh"));
  EXPECT_EQ(gc.num_nodes(), 14);
  EXPECT_EQ(gc.nodes, g.nodes);
  EXPECT_EQ(gc.tets, g.tets);
  const TetMesh m = load_tet_mesh(good("medit_two_domains.mesh"));
  const TetMesh mc = load_tet_mesh(good("medit_crlf.mesh"));
  EXPECT_EQ(mc.num_tets(), 2);
  EXPECT_EQ(mc.nodes, m.nodes);
  EXPECT_EQ(mc.tets, m.tets);
  EXPECT_EQ(mc.tet_domain, m.tet_domain);
  const SurfaceMesh o = read_surface(good("off_comments.off"));
  const SurfaceMesh oc = read_surface(good("off_crlf.off"));
  EXPECT_EQ(oc.num_faces(), 4);
  EXPECT_EQ(oc.V, o.V);
  EXPECT_EQ(oc.F, o.F);
}

TEST(GoodFiles, FormatDetection) {
  EXPECT_EQ(detect_surface_format("a.surf.gii"), SurfaceFormat::Gifti);
  EXPECT_EQ(detect_surface_format("a.STL"), SurfaceFormat::Stl);
  EXPECT_EQ(detect_surface_format("a.vtu"), SurfaceFormat::VolumeMesh);
  EXPECT_EQ(detect_mesh_format("a.msh"), MeshFormat::Gmsh);
  try {
    (void)detect_mesh_format("a.obj");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "unsupported");
  }
  EXPECT_THROW((void)read_surface("/nonexistent/x.off"), IoError);
}

}  // namespace
}  // namespace cf
