// Snapshot export writers (host/io/export.hpp): every format read back by cortexfold's own
// readers (OFF exact, STL float32, GIFTI surface float32 + textures), the binary VTU's arrays
// decoded exactly, the PVD series, file names, and the --format parser.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

#include "host/core/error.hpp"
#include "host/io/export.hpp"
#include "host/io/io_detail.hpp"
#include "host/io/surface_formats.hpp"
#include "testutil.hpp"

using namespace cf;
namespace fs = std::filesystem;

namespace {

// A tetrahedron's boundary in "millimetres", off the origin, with non-representable decimals.
ExportFrame frame() {
  ExportFrame fr;
  fr.step = 40;
  fr.t = 0.0123456789;
  fr.surface.V.resize(4, 3);
  fr.surface.V << 12.5, -7.25, 40.1, 42.5 / 3, -7.25, 40.1, 12.5, 22.75 + 1e-9, 40.1, 12.5, -7.25, 70.3;
  fr.surface.F.resize(4, 3);
  fr.surface.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  fr.textures = {{"A2", {0.1, -0.2, 1.0 / 3, 4e-5}}, {"displacement_magnitude", {0, 1, 2, 3.5}}};
  MatX3r d(4, 3);
  d << 1, 2, 3, 4, 5, 6, 7, 8, 9, -1, -2, 1.0 / 7;
  fr.vectors = {{"displacement", d}};
  return fr;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The base64 payload of <DataArray ... Name="name" ...> (header + data encoded separately).
std::vector<double> vtu_doubles(const std::string& xml, const std::string& name) {
  const std::regex re("Name=\"" + name + "\"[^>]*format=\"binary\">\\n([A-Za-z0-9+/=]+)\\n");
  std::smatch m;
  EXPECT_TRUE(std::regex_search(xml, m, re)) << name;
  const std::string text = m[1];
  // 8-byte header -> 12 base64 characters.
  const std::string head = io_detail::base64_decode(text.substr(0, 12), "vtu", 0);
  std::uint64_t nbytes = 0;
  std::memcpy(&nbytes, head.data(), 8);
  const std::string body = io_detail::base64_decode(text.substr(12), "vtu", 0);
  EXPECT_EQ(body.size(), nbytes);
  std::vector<double> v(nbytes / 8);
  std::memcpy(v.data(), body.data(), nbytes);
  return v;
}

}  // namespace

TEST(Export, OffRoundTripIsExactAndStlWithinFloat32) {
  const fs::path dir = cf::test::scratch_dir("export_off_stl");
  const ExportFrame fr = frame();
  const auto off = write_export_frame(fr, ExportFormat::Off, dir, "run");
  ASSERT_EQ(off, std::vector<fs::path>{dir / "run_step40.off"});
  const SurfaceMesh a = read_surface(off[0].string());
  EXPECT_TRUE(a.V == fr.surface.V);  // bit for bit
  EXPECT_TRUE(a.F == fr.surface.F);
  const auto stl = write_export_frame(fr, ExportFormat::Stl, dir, "run");
  const SurfaceMesh b = read_surface(stl[0].string());
  ASSERT_EQ(b.num_vertices(), 4);
  ASSERT_EQ(b.num_faces(), 4);
  // STL welds by position: map each read vertex to the frame's and compare at float32.
  for (index_t f = 0; f < 4; ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d got = b.V.row(b.F(f, k)), want = fr.surface.V.row(fr.surface.F(f, k));
      EXPECT_LE((got - want).norm(), 1e-6 * want.norm()) << f << " " << k;
    }
}

TEST(Export, GiftiSurfaceAndTexturesReadBack) {
  const fs::path dir = cf::test::scratch_dir("export_gifti");
  const ExportFrame fr = frame();
  const auto files = write_export_frame(fr, ExportFormat::Gifti, dir, "run");
  ASSERT_EQ(files, (std::vector<fs::path>{dir / "run_step40.surf.gii", dir / "run_step40.shape.gii"}));
  const SurfaceMesh s = read_gifti_surface(files[0].string());
  EXPECT_TRUE(s.F == fr.surface.F);
  for (index_t i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(s.V(i, k), static_cast<double>(static_cast<float>(fr.surface.V(i, k))));
  const auto tex = read_gifti_textures(files[1].string());
  ASSERT_EQ(tex.size(), 2u);
  EXPECT_EQ(tex[0].name, "A2");
  EXPECT_EQ(tex[1].name, "displacement_magnitude");
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_EQ(tex[0].values[i], static_cast<double>(static_cast<float>(fr.textures[0].values[i])));
  // Without textures only the surface is written.
  ExportFrame bare = fr;
  bare.textures.clear();
  EXPECT_EQ(write_export_frame(bare, ExportFormat::Gifti, dir, "bare").size(), 1u);
  EXPECT_FALSE(fs::exists(dir / "bare_step40.shape.gii"));
}

TEST(Export, VtuIsBinaryAndExact) {
  const fs::path dir = cf::test::scratch_dir("export_vtu");
  const ExportFrame fr = frame();
  const auto files = write_export_frame(fr, ExportFormat::Vtu, dir, "run");
  const std::string xml = slurp(files.at(0));
  EXPECT_EQ(xml.find("format=\"ascii\""), std::string::npos);
  EXPECT_NE(xml.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_NE(xml.find("NumberOfPoints=\"4\" NumberOfCells=\"4\""), std::string::npos);
  const std::vector<double> p = vtu_doubles(xml, "Points");
  ASSERT_EQ(p.size(), 12u);
  for (Eigen::Index i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(p[static_cast<std::size_t>(3 * i + k)], fr.surface.V(i, k));
  EXPECT_EQ(vtu_doubles(xml, "A2"), fr.textures[0].values);
  const std::vector<double> d = vtu_doubles(xml, "displacement");
  ASSERT_EQ(d.size(), 12u);
  EXPECT_EQ(d[11], 1.0 / 7);
  ExportFrame bad = fr;
  bad.textures[0].values.pop_back();
  EXPECT_THROW(write_export_frame(bad, ExportFormat::Vtu, dir, "bad"), std::invalid_argument);
}

TEST(Export, PvdListsTheStepsRelativeToItsFolder) {
  const fs::path dir = cf::test::scratch_dir("export_pvd");
  write_pvd(dir / "run.pvd", {{0.0, dir / "run_step0.vtu"}, {0.1 + 0.2, dir / "run_step20.vtu"}});
  const std::string x = slurp(dir / "run.pvd");
  EXPECT_NE(x.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_NE(x.find("timestep=\"0\" group=\"\" part=\"0\" file=\"run_step0.vtu\""), std::string::npos) << x;
  EXPECT_NE(x.find("timestep=\"0.30000000000000004\" group=\"\" part=\"0\" file=\"run_step20.vtu\""), std::string::npos)
      << x;
}

TEST(Export, FormatListAndNames) {
  EXPECT_EQ(parse_export_formats("gifti, VTU,off,gifti", "--format"),
            (std::vector<ExportFormat>{ExportFormat::Gifti, ExportFormat::Vtu, ExportFormat::Off}));
  EXPECT_EQ(parse_export_formats("stl,xdmf", "--format"),
            (std::vector<ExportFormat>{ExportFormat::Stl, ExportFormat::Xdmf}));
  try {
    parse_export_formats("gifti,obj", "--format");
    FAIL() << "obj accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown format 'obj'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_export_formats("", "--format"), UsageError);
  EXPECT_EQ(export_file("o", "run", 7, ".surf.gii"), fs::path("o") / "run_step7.surf.gii");
  EXPECT_TRUE(export_files("o", "run", 7, ExportFormat::Xdmf, true).empty());
}
