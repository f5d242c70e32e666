// GIFTI metadata and intents: what the writer's options put in the file is read back by our
// reader, by nibabel (/usr/bin/python3) and by Connectome Workbench (`wb_command
// -file-information`, Debian connectome-workbench; skipped with a message when absent).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "host/core/error.hpp"
#include "host/io/io_detail.hpp"
#include "host/io/surface_formats.hpp"
#include "host/io/surface_io.hpp"
#include "io_test_paths.hpp"

namespace cf {
namespace {

namespace fs = std::filesystem;

// A closed octahedron of radius 30 mm around (5, -10, 20), outward-oriented.
SurfaceMesh gii_octahedron() {
  SurfaceMesh s;
  s.V.resize(6, 3);
  s.V << 35, -10, 20, -25, -10, 20, 5, 20, 20, 5, -40, 20, 5, -10, 50, 5, -10, -10;
  s.F.resize(8, 3);
  s.F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  return s;
}

std::vector<SurfaceTexture> gii_textures() {
  return {{"curvature", {0.5, -0.25, 1, 2, 3, 4}}, {"A2", {1, 1, 1, 1.5, 2, 2}}, {"zscore", {0, 1, -1, 2, -2, 0}}};
}

std::string gii_run(const std::string& cmd, const fs::path& out, int* status) {
  *status = std::system((cmd + " > " + out.string() + " 2>&1").c_str());
  return io_detail::read_whole_file(out.string());
}

TEST(GiftiMeta, SurfaceOptionsAreReadBack) {
  const fs::path dir = test::scratch_dir("io_gifti_meta_surface");
  GiftiSurfaceOptions o;
  o.structure = "lh";
  o.structure_secondary = "Pial";
  o.geometric_type = GiftiGeometricType::Spherical;
  o.data_space = o.transformed_space = "NIFTI_XFORM_SCANNER_ANAT";
  o.transform(0, 3) = 1.5;
  o.transform(2, 3) = -22.25;
  const std::string p = (dir / "s.surf.gii").string();
  write_gifti_surface(gii_octahedron(), p, o);
  SurfaceMetadata m;
  const SurfaceMesh s = read_surface(p, &m);
  EXPECT_EQ(s.V, gii_octahedron().V);  // float32-exact coordinates
  EXPECT_EQ(m.format, SurfaceFormat::Gifti);
  EXPECT_EQ(m.structure_primary, "CortexLeft");
  EXPECT_EQ(m.structure_secondary, "Pial");
  EXPECT_EQ(m.geometric_type, "Spherical");
  EXPECT_EQ(m.data_space, "NIFTI_XFORM_SCANNER_ANAT");
  EXPECT_EQ(m.transformed_space, "NIFTI_XFORM_SCANNER_ANAT");
  ASSERT_TRUE(m.has_transform);
  EXPECT_EQ(m.transform, o.transform);
  // The default writer (write_surface .gii) states the geometric type and an unknown frame.
  write_surface(gii_octahedron(), p);
  read_surface(p, &m);
  EXPECT_EQ(m.structure_primary, "");
  EXPECT_EQ(m.geometric_type, "Anatomical");
  EXPECT_EQ(m.data_space, "NIFTI_XFORM_UNKNOWN");
  EXPECT_TRUE(m.transform.isIdentity(0.0));
}

TEST(GiftiMeta, TextureIntentsAndStructureAreReadBack) {
  const fs::path dir = test::scratch_dir("io_gifti_meta_textures");
  const std::string p = (dir / "t.func.gii").string();
  GiftiTextureOptions o;
  o.structure = "CortexRight";
  o.intents = {GiftiIntent::Shape, GiftiIntent::None, GiftiIntent::Normal};
  write_gifti_textures(gii_textures(), p, o);
  std::vector<GiftiTextureInfo> info;
  std::string structure;
  const auto tex = read_gifti_textures(p, &info, &structure);
  ASSERT_EQ(tex.size(), 3u);
  ASSERT_EQ(info.size(), 3u);
  EXPECT_EQ(structure, "CortexRight");
  EXPECT_EQ(info[0].intent, "NIFTI_INTENT_SHAPE");
  EXPECT_EQ(info[1].intent, "NIFTI_INTENT_NONE");
  EXPECT_EQ(info[2].intent, "NIFTI_INTENT_NORMAL");
  EXPECT_EQ(tex[1].name, "A2");
  EXPECT_EQ(tex[1].values, gii_textures()[1].values);
  // Default options: every array a shape, no structure (today's files).
  write_gifti_textures(gii_textures(), p);
  (void)read_gifti_textures(p, &info, &structure);
  EXPECT_EQ(structure, "");
  for (const auto& i : info) EXPECT_EQ(i.intent, "NIFTI_INTENT_SHAPE");
}

TEST(GiftiMeta, BadOptionsAreUsageErrorsThatListTheChoices) {
  const fs::path dir = test::scratch_dir("io_gifti_meta_bad");
  EXPECT_EQ(gifti_structure_name("RH"), "CortexRight");
  EXPECT_EQ(gifti_structure_name("left"), "CortexLeft");
  EXPECT_EQ(gifti_structure_name("both"), "Cortex");
  EXPECT_EQ(gifti_structure_name("cerebellum"), "Cerebellum");
  try {
    (void)gifti_structure_name("LeftCortex");
    FAIL() << "accepted 'LeftCortex'";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown anatomical structure 'LeftCortex'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("CortexLeft, CortexRight"), std::string::npos) << e.what();
  }
  GiftiSurfaceOptions o;
  o.data_space = "NIFTI_XFORM_SCANNER";
  EXPECT_THROW(write_gifti_surface(gii_octahedron(), (dir / "s.surf.gii").string(), o), UsageError);
  GiftiTextureOptions t;
  t.intents = {GiftiIntent::Shape};
  EXPECT_THROW(write_gifti_textures(gii_textures(), (dir / "t.shape.gii").string(), t), UsageError);
  EXPECT_FALSE(fs::exists(dir / "s.surf.gii"));
  EXPECT_FALSE(fs::exists(dir / "t.shape.gii"));
}

TEST(GiftiMeta, NibabelSeesTheIntentsAndMetadata) {
  if (std::system("/usr/bin/python3 -c 'import nibabel' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "/usr/bin/python3 cannot import nibabel (Debian python3-nibabel)";
  }
  const fs::path dir = test::scratch_dir("io_gifti_meta_nibabel");
  GiftiSurfaceOptions so;
  so.structure = "CortexLeft";
  so.structure_secondary = "Pial";
  so.data_space = so.transformed_space = "NIFTI_XFORM_SCANNER_ANAT";
  write_gifti_surface(gii_octahedron(), (dir / "b.surf.gii").string(), so);
  so.geometric_type = GiftiGeometricType::Spherical;
  write_gifti_surface(gii_octahedron(), (dir / "b.sphere.surf.gii").string(), so);
  const auto tex = gii_textures();
  write_gifti_textures({tex[0]}, (dir / "b.shape.gii").string(), {"CortexLeft", {GiftiIntent::Shape}});
  write_gifti_textures({tex[1], tex[2]}, (dir / "b.func.gii").string(),
                       {"CortexLeft", {GiftiIntent::None, GiftiIntent::Normal}});
  const std::string script = (dir / "check.py").string();
  std::ofstream(script) << "import nibabel as nib\n"
                           "from nibabel.nifti1 import intent_codes\n"
                           "d='" +
                               dir.string() +
                               "/'\n"
                               "for f in ['b.surf.gii','b.sphere.surf.gii','b.shape.gii','b.func.gii']:\n"
                               "  g=nib.load(d+f)\n"
                               "  print(f, g.meta.get('AnatomicalStructurePrimary'))\n"
                               "  for a in g.darrays:\n"
                               "    m=a.meta\n"
                               "    print(' ', intent_codes.niistring[a.intent], a.data.shape, m.get('Name'),\n"
                               "          m.get('AnatomicalStructurePrimary'), m.get('AnatomicalStructureSecondary'),\n"
                               "          m.get('GeometricType'), a.coordsys.dataspace if a.coordsys else None,\n"
                               "          a.coordsys.xformspace if a.coordsys else None)\n";
  int status = 0;
  const std::string out = gii_run("/usr/bin/python3 -W error " + script, dir / "check.out", &status);
  ASSERT_EQ(status, 0) << out;
  // nibabel gives the spaces as NIfTI codes (1 = NIFTI_XFORM_SCANNER_ANAT) and a default
  // coordinate system (0 = NIFTI_XFORM_UNKNOWN) to the arrays that have none.
  EXPECT_EQ(out,
            "b.surf.gii CortexLeft\n"
            "  NIFTI_INTENT_POINTSET (6, 3) None CortexLeft Pial Anatomical 1 1\n"
            "  NIFTI_INTENT_TRIANGLE (8, 3) None None None None 0 0\n"
            "b.sphere.surf.gii CortexLeft\n"
            "  NIFTI_INTENT_POINTSET (6, 3) None CortexLeft Pial Spherical 1 1\n"
            "  NIFTI_INTENT_TRIANGLE (8, 3) None None None None 0 0\n"
            "b.shape.gii CortexLeft\n"
            "  NIFTI_INTENT_SHAPE (6,) curvature None None None 0 0\n"
            "b.func.gii CortexLeft\n"
            "  NIFTI_INTENT_NONE (6,) A2 None None None 0 0\n"
            "  NIFTI_INTENT_NORMAL (6,) zscore None None None 0 0\n");
}

TEST(GiftiMeta, WorkbenchRecognisesTheStructureAndNothingIsInvalid) {
  if (std::system("command -v wb_command >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "wb_command is not on PATH (Connectome Workbench: apt-get install connectome-workbench, "
                    "listed in scripts/install-deps.sh)";
  }
  const fs::path dir = test::scratch_dir("io_gifti_meta_workbench");
  GiftiSurfaceOptions so;
  so.structure = "lh";
  so.structure_secondary = "Pial";
  so.data_space = so.transformed_space = "NIFTI_XFORM_SCANNER_ANAT";
  write_gifti_surface(gii_octahedron(), (dir / "w.surf.gii").string(), so);
  so.structure = "rh";
  so.geometric_type = GiftiGeometricType::Spherical;
  write_gifti_surface(gii_octahedron(), (dir / "w.sphere.surf.gii").string(), so);
  const auto tex = gii_textures();
  write_gifti_textures({tex[0]}, (dir / "w.shape.gii").string(), {"lh", {GiftiIntent::Shape}});
  write_gifti_textures({tex[1], tex[2]}, (dir / "w.func.gii").string(),
                       {"lh", {GiftiIntent::None, GiftiIntent::Normal}});
  struct Want {
    const char* file;
    std::vector<std::string> lines;
  };
  const Want wants[] = {
      {"w.surf.gii",
       {"Type:", "Surface", "Structure:", "CortexLeft", "Number of Vertices:", "6", "Number of Triangles:", "8",
        "Normal Vectors Correct:", "true", "Surface Type (Primary):", "Anatomical",
        "Surface Type (Secondary):", "Pial"}},
      {"w.sphere.surf.gii",
       {"Structure:", "CortexRight", "Surface Type (Primary):", "Spherical", "Surface Type (Secondary):", "Pial"}},
      {"w.shape.gii", {"Type:", "Metric", "Structure:", "CortexLeft", "Number of Maps:", "1", "curvature"}},
      {"w.func.gii", {"Type:", "Metric", "Structure:", "CortexLeft", "Number of Maps:", "2", "A2", "zscore"}},
  };
  for (const Want& w : wants) {
    SCOPED_TRACE(w.file);
    int status = 0;
    // Workbench's command line runs without a display; offscreen keeps Qt from looking for one.
    const std::string out = gii_run("QT_QPA_PLATFORM=offscreen wb_command -file-information " + (dir / w.file).string(),
                                    dir / (std::string(w.file) + ".txt"), &status);
    ASSERT_EQ(status, 0) << out;
    EXPECT_EQ(out.find("Invalid"), std::string::npos) << out;
    EXPECT_EQ(out.find("ERROR"), std::string::npos) << out;
    // Each "Key:" is followed on its line by the wanted value (whitespace-separated).
    for (std::size_t k = 0; k < w.lines.size(); ++k) {
      const std::string& key = w.lines[k];
      if (key.back() != ':') {
        EXPECT_NE(out.find(key), std::string::npos) << key << "\n" << out;
        continue;
      }
      const std::size_t at = out.find("\n" + key);
      ASSERT_NE(at, std::string::npos) << key << "\n" << out;
      const std::string line = out.substr(at + 1, out.find('\n', at + 1) - at - 1);
      std::string rest = line.substr(key.size());
      rest.erase(0, rest.find_first_not_of(' '));
      rest.erase(rest.find_last_not_of(' ') + 1);
      EXPECT_EQ(rest, w.lines[k + 1]) << line;
      ++k;
    }
  }
}

}  // namespace
}  // namespace cf
