// Every writer round-trips through its reader: positions bit-exact for text %.17g and
// float64 binary formats, to float32 rounding for STL and float32 GIFTI; connectivity and
// sub-domain ids exact. On a tiny hand-built mesh and on the real dHCP mesh / ferret surface.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "host/core/error.hpp"
#include "host/io/io_detail.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/surface_formats.hpp"
#include "host/io/surface_io.hpp"
#include "host/io/vtu.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "io_test_paths.hpp"

namespace cf {
namespace {

// The unit cube split into 6 tets around the diagonal 0-6 (Kuhn), scaled by 1/3 and shifted
// so the coordinates are not short decimals; sub-domains 1..6 so their round trip is visible.
TetMesh kuhn_cube() {
  TetMesh m;
  m.source = "kuhn_cube";
  m.nodes.resize(8, 3);
  const double c[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) m.nodes(i, k) = c[i][k] / 3.0 + 0.1 * (k + 1) + 1e-13 * i;
  const int t[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
  m.tets.resize(6, 4);
  for (int e = 0; e < 6; ++e)
    for (int k = 0; k < 4; ++k) m.tets(e, k) = t[e][k];
  m.tet_domain = {1, 2, 3, 4, 5, 6};
  m.reset_input_ids();
  validate_tet_mesh(m);
  return m;
}

void expect_same_mesh(const TetMesh& a, const TetMesh& b) {
  ASSERT_EQ(a.num_nodes(), b.num_nodes());
  ASSERT_EQ(a.num_tets(), b.num_tets());
  for (index_t i = 0; i < a.num_nodes(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.nodes(i, k), b.nodes(i, k)) << "node " << i;  // bit-exact
  for (index_t e = 0; e < a.num_tets(); ++e)
    for (int k = 0; k < 4; ++k) ASSERT_EQ(a.tets(e, k), b.tets(e, k)) << "tet " << e;
  ASSERT_EQ(a.tet_domain, b.tet_domain);
}

void roundtrip_all_volume_formats(const TetMesh& m, const std::string& dir) {
  const std::size_t nb = static_cast<std::size_t>(extract_surface(m).surface.num_faces());
  struct Case {
    std::string file;
    MeshFormat fmt;
  };
  for (const Case& c : {Case{"out_netgen.mesh", MeshFormat::Netgen}, Case{"out_medit.mesh", MeshFormat::Medit},
                        Case{"out.msh", MeshFormat::Gmsh}, Case{"out.vtu", MeshFormat::Vtu}}) {
    SCOPED_TRACE(c.file);
    const std::string p = dir + "/" + c.file;
    write_tet_mesh(m, p, c.fmt);
    EXPECT_EQ(detect_mesh_format(p), c.fmt);
    TetMesh r = read_tet_mesh(p);
    expect_same_mesh(m, r);
    // Written tets are positive: nothing to reorient; the written boundary is the derived one.
    EXPECT_EQ(validate_tet_mesh(r).reoriented, 0);
    if (c.fmt != MeshFormat::Vtu) {
      EXPECT_EQ(static_cast<std::size_t>(r.file_triangles.rows()), nb);
    }
    EXPECT_EQ(extract_surface(r).surface.num_faces(), static_cast<index_t>(nb));  // checks file_triangles
  }
  const std::string p = dir + "/out_ascii.vtu";
  write_vtu(m, p, VtuEncoding::Ascii);
  expect_same_mesh(m, read_tet_mesh(p));
}

TEST(RoundTrip, TinyMeshThroughEveryVolumeFormat) {
  const auto dir = test::scratch_dir("io_roundtrip_tiny");
  const TetMesh m = kuhn_cube();
  ASSERT_EQ(extract_surface(m).surface.num_faces(), 12);
  roundtrip_all_volume_formats(m, dir.string());
}

TEST(RoundTrip, RealMeshThroughEveryVolumeFormat) {
  CF_IO_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  const auto dir = test::scratch_dir("io_roundtrip_real");
  const TetMesh m = load_tet_mesh(path);
  roundtrip_all_volume_formats(m, dir.string());
}

// Decodes one named DataArray of a .vtu written by write_vtu (test-side check of the fields).
std::vector<double> vtu_array(const std::string& path, const std::string& section, const std::string& name) {
  const std::string text = io_detail::read_whole_file(path);
  const io_detail::XmlElement root = io_detail::parse_xml(text, path);
  const io_detail::XmlElement* sec = root.child("UnstructuredGrid")->child("Piece")->child(section);
  for (const auto* da : sec->children_named("DataArray")) {
    if (*da->attr("Name") != name) continue;
    std::vector<double> v;
    if (*da->attr("format") == "ascii") {
      std::istringstream is(da->text);
      double x;
      while (is >> x) v.push_back(x);
      return v;
    }
    // header (12 base64 chars = UInt64 byte count) + data
    std::string compact;
    for (char ch : da->text)
      if (!std::isspace(static_cast<unsigned char>(ch))) compact += ch;
    const std::string bytes = io_detail::base64_decode(compact.substr(12), path, 0);
    const bool is_int = *da->attr("type") == "Int32";
    for (std::size_t k = 0; k < bytes.size() / (is_int ? 4 : 8); ++k)
      v.push_back(io_detail::scalar_as_double(bytes.data(), k, is_int ? io_detail::Scalar::I32 : io_detail::Scalar::F64,
                                              false));
    return v;
  }
  return {};
}

TEST(RoundTrip, VtuFieldsAreWrittenExactly) {
  const auto dir = test::scratch_dir("io_vtu_fields");
  const TetMesh m = kuhn_cube();
  MeshField pscalar{"temperature", 1, {}}, pvec{"displacement", 3, {}}, cscalar{"growth", 1, {}};
  for (index_t i = 0; i < m.num_nodes(); ++i) {
    pscalar.data.push_back(1.0 / (i + 3));
    for (int k = 0; k < 3; ++k) pvec.data.push_back(std::sqrt(2.0) * i + k);
  }
  for (index_t e = 0; e < m.num_tets(); ++e) cscalar.data.push_back(std::exp(-e / 7.0));
  for (VtuEncoding enc : {VtuEncoding::Ascii, VtuEncoding::Base64}) {
    const std::string p = (dir / (enc == VtuEncoding::Ascii ? "a.vtu" : "b.vtu")).string();
    write_vtu(m, p, enc, {pscalar, pvec}, {cscalar});
    EXPECT_EQ(vtu_array(p, "PointData", "temperature"), pscalar.data);
    EXPECT_EQ(vtu_array(p, "PointData", "displacement"), pvec.data);
    EXPECT_EQ(vtu_array(p, "CellData", "growth"), cscalar.data);
    EXPECT_EQ(vtu_array(p, "CellData", "domain"), (std::vector<double>{1, 2, 3, 4, 5, 6}));
    expect_same_mesh(m, read_tet_mesh(p));
  }
  MeshField wrong{"bad", 1, {1.0, 2.0}};
  EXPECT_THROW(write_vtu(m, (dir / "c.vtu").string(), VtuEncoding::Base64, {wrong}), UsageError);
  EXPECT_THROW(write_tet_mesh(m, (dir / "c.mesh").string(), MeshFormat::Auto, {pscalar}), UsageError);
}

TEST(RoundTrip, WritersAreAtomicAndLeaveNoTemporaryFiles) {
  const auto dir = test::scratch_dir("io_atomic");
  const TetMesh m = kuhn_cube();
  write_tet_mesh(m, (dir / "a.mesh").string());
  write_surface(extract_surface(m).surface, (dir / "a.off").string());
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++n;
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
  }
  EXPECT_EQ(n, 2);
  EXPECT_THROW(write_tet_mesh(m, (dir / "no_such_dir" / "a.mesh").string()), IoError);
}

// ----------------------------------------------------------------------------- surfaces
void expect_same_surface(const SurfaceMesh& a, const SurfaceMesh& b, double rel_tol) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_faces(), b.num_faces());
  for (index_t i = 0; i < a.num_vertices(); ++i)
    for (int k = 0; k < 3; ++k) {
      if (rel_tol == 0) {
        ASSERT_EQ(a.V(i, k), b.V(i, k)) << "vertex " << i;
      } else {
        ASSERT_NEAR(a.V(i, k), b.V(i, k), rel_tol * std::abs(a.V(i, k))) << "vertex " << i;
      }
    }
  for (index_t f = 0; f < a.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.F(f, k), b.F(f, k)) << "face " << f;
}

void roundtrip_surface(const SurfaceMesh& s, const std::string& dir) {
  write_surface(s, dir + "/s.off");
  expect_same_surface(s, read_surface(dir + "/s.off"), 0.0);

  SurfaceTexture t1{"curvature", {}}, t2{"sulc", {}};
  for (index_t i = 0; i < s.num_vertices(); ++i) {
    t1.values.push_back(std::sin(0.1 * i) / 3.0);
    t2.values.push_back(-1.0 / (i + 1));
  }
  write_surface(s, dir + "/s.ply", {t1, t2});
  std::vector<SurfaceTexture> props;
  expect_same_surface(s, read_ply(dir + "/s.ply", &props), 0.0);
  ASSERT_EQ(props.size(), 2u);
  EXPECT_EQ(props[0].name, "curvature");
  EXPECT_EQ(props[0].values, t1.values);
  EXPECT_EQ(props[1].values, t2.values);

  write_gifti_surface(s, dir + "/s64.surf.gii", GiftiPrecision::Float64);
  expect_same_surface(s, read_surface(dir + "/s64.surf.gii"), 0.0);
  write_surface(s, dir + "/s32.surf.gii");  // float32
  expect_same_surface(s, read_surface(dir + "/s32.surf.gii"), 1e-6);

  write_gifti_textures({t1, t2}, dir + "/t.shape.gii");
  const auto tex = read_gifti_textures(dir + "/t.shape.gii");
  ASSERT_EQ(tex.size(), 2u);
  EXPECT_EQ(tex[0].name, "curvature");
  EXPECT_EQ(tex[1].name, "sulc");
  for (std::size_t i = 0; i < t1.values.size(); ++i) {
    ASSERT_EQ(tex[0].values[i], static_cast<double>(static_cast<float>(t1.values[i])));
    ASSERT_EQ(tex[1].values[i], static_cast<double>(static_cast<float>(t2.values[i])));
  }

  // STL: float32 corners, welded back. Distinct float32 positions give the same vertex count;
  // every face's corners match the original to float32 rounding.
  write_surface(s, dir + "/s.stl");
  const SurfaceMesh st = read_surface(dir + "/s.stl");
  ASSERT_EQ(st.num_faces(), s.num_faces());
  EXPECT_EQ(st.num_vertices(), s.num_vertices());
  for (index_t f = 0; f < s.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        ASSERT_EQ(st.V(st.F(f, k), d), static_cast<double>(static_cast<float>(s.V(s.F(f, k), d))));
}

TEST(RoundTrip, TinySurfaceThroughEverySurfaceFormat) {
  const auto dir = test::scratch_dir("io_surf_tiny");
  roundtrip_surface(extract_surface(kuhn_cube()).surface, dir.string());
}

TEST(RoundTrip, RealSurfaceThroughEverySurfaceFormat) {
  CF_IO_REQUIRE_SHARED(path, "ferret_P0_smooth.off");
  const auto dir = test::scratch_dir("io_surf_real");
  roundtrip_surface(read_surface(path), dir.string());
}

TEST(RoundTrip, GiftiOutputIsReadByNibabel) {
  const char* py = "/usr/bin/python3";
  if (std::system("/usr/bin/python3 -c 'import nibabel' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << py << " cannot import nibabel";
  }
  const auto dir = test::scratch_dir("io_nibabel");
  const SurfaceMesh s = extract_surface(kuhn_cube()).surface;
  write_gifti_surface(s, (dir / "s64.surf.gii").string(), GiftiPrecision::Float64);
  write_surface(s, (dir / "s32.surf.gii").string());
  SurfaceTexture t{"thickness", {}};
  for (index_t i = 0; i < s.num_vertices(); ++i) t.values.push_back(0.25 * i);
  write_gifti_textures({t}, (dir / "t.shape.gii").string());
  // nibabel prints: #V #F, vertex 0, face 0, dtype; and the texture values.
  const std::string out = (dir / "nib.txt").string();
  const std::string cmd = std::string(py) +
                          " -c \"import nibabel as nib, sys\n"
                          "for f in ['s64.surf.gii','s32.surf.gii']:\n"
                          "  g=nib.load('" +
                          dir.string() +
                          "/'+f); p,t=g.agg_data(('pointset','triangle'))\n"
                          "  print(p.shape[0], t.shape[0], repr(float(p[1][0])), list(t[0]), p.dtype, t.dtype)\n"
                          "g=nib.load('" +
                          dir.string() +
                          "/t.shape.gii'); d=g.darrays[0]\n"
                          "print(d.meta['Name'], list(map(float, d.data)))\n\" > " +
                          out + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << io_detail::read_whole_file(out);
  char v1[40];
  std::snprintf(v1, sizeof v1, "%.17g", s.V(1, 0));
  char v1f[40];
  std::snprintf(v1f, sizeof v1f, "%.17g", static_cast<double>(static_cast<float>(s.V(1, 0))));
  const std::string f0 =
      "[" + std::to_string(s.F(0, 0)) + ", " + std::to_string(s.F(0, 1)) + ", " + std::to_string(s.F(0, 2)) + "]";
  std::istringstream got(io_detail::read_whole_file(out));
  std::string l1, l2, l3;
  std::getline(got, l1);
  std::getline(got, l2);
  std::getline(got, l3);
  const std::string counts = std::to_string(s.num_vertices()) + " " + std::to_string(s.num_faces()) + " ";
  EXPECT_EQ(l1.rfind(counts, 0), 0u) << l1;
  EXPECT_NE(l1.find(f0), std::string::npos) << l1;
  EXPECT_NE(l1.find("float64 int32"), std::string::npos) << l1;
  EXPECT_NE(l2.find("float32 int32"), std::string::npos) << l2;
  // repr() of the float64 value is the shortest round-trip string; compare numerically.
  const double p64 = std::strtod(l1.substr(counts.size()).c_str(), nullptr);
  const double p32 = std::strtod(l2.substr(counts.size()).c_str(), nullptr);
  EXPECT_EQ(p64, s.V(1, 0)) << v1;
  EXPECT_EQ(p32, static_cast<double>(static_cast<float>(s.V(1, 0)))) << v1f;
  EXPECT_EQ(l3.substr(0, 10), "thickness ");
  EXPECT_NE(l3.find("[0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75]"), std::string::npos) << l3;  // 8 vertices
}

}  // namespace
}  // namespace cf
