// `cortexfold mesh` end to end: exit codes and messages for bad values, output files that read
// back, and bit-identical output of two Delaunay runs. Runs the built binary
// ($CORTEXFOLD_BINARY_DIR, else the configured build folder, /cortexfold); skips when it has not
// been built.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "host/io/mesh_io.hpp"
#include "host/mesh/surface_mesh.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

namespace fs = std::filesystem;

std::string binary() {
  const char* b = std::getenv("CORTEXFOLD_BINARY_DIR");
  const fs::path p = fs::path(b ? b : cf::kBinaryDir) / "cortexfold";
  return fs::exists(p) ? p.string() : std::string();
}

struct CmdResult {
  int code = -1;
  std::string out;  // stdout + stderr
};

CmdResult run(const std::string& args, const fs::path& scratch) {
  const fs::path log = scratch / "out.txt";
  const std::string cmd = binary() + " " + args + " > '" + log.string() + "' 2>&1";
  CmdResult r;
  const int status = std::system(cmd.c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  r.out = ss.str();
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

#define CF_REQUIRE_BINARY()                                                                \
  if (binary().empty()) {                                                                  \
    GTEST_SKIP() << "cortexfold binary not built in $CORTEXFOLD_BINARY_DIR (build target " \
                    "'cortexfold' to run this)";                                           \
  }

TEST(CmdMesh, BadValuesAreUsageErrorsNamingTheOption) {
  CF_REQUIRE_BINARY();
  const fs::path d = test::scratch_dir("cmd_mesh_usage");
  const std::string out = " -o '" + (d / "x.mesh").string() + "'";
  const std::pair<std::string, std::string> cases[] = {
      {"mesh ellipsoid --axes 1,-0.8,0.6 --size 0.1" + out, "--axes"},
      {"mesh ellipsoid --axes 1,0.8 --size 0.1" + out, "--axes"},
      {"mesh ellipsoid --axes 1,0.8,zz --size 0.1" + out, "--axes"},
      {"mesh ellipsoid --axes 1,0.8,0.6 --size 0" + out, "--size"},
      {"mesh ellipsoid --axes 1,0.8,0.6 --size -0.1" + out, "--size"},
      {"mesh ellipsoid --axes 1,0.8,0.6 --size 0.7" + out, "--size"},
      {"mesh ellipsoid --axes 1,0.8,0.6 --size 0.1 --algorithm frontal" + out, "--algorithm"},
      {"mesh ellipsoid --axes 1,0.8,0.6 --size 0.1 --graded" + out, "--core-size"},
      {"mesh ellipsoid --axes 1,0.8,0.6 --size 0.1 --graded --core-size 0.05" + out, "--core-size"},
      {"mesh ellipsoid --axes 1,0.8,0.6 --size 0.1 --core-size 0.3" + out, "--graded"},
      {"mesh ellipsoid --axes 1,0.8,0.6 --size 0.1 --threads -2" + out, "--threads"},
      {"mesh ellipsoid --axes 1,0.8,0.6 --size 0.1 -o '" + (d / "x.stl").string() + "'", "-o"},
      {"mesh ellipsoid --axes 1,0.8,0.6 --size 0.1 --format obj" + out, "--format"},
      {"mesh from-surface some.off --size -1" + out, "--size"},
  };
  for (const auto& [args, word] : cases) {
    const CmdResult r = run(args, d);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(word), std::string::npos) << args << "\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(d / "x.mesh"));
}

TEST(CmdMesh, UnwritableOutputIsIoErrorBeforeMeshing) {
  CF_REQUIRE_BINARY();
  const fs::path d = test::scratch_dir("cmd_mesh_io");
  const CmdResult r =
      run("mesh ellipsoid --axes 1,1,1 --size 0.01 -o '" + (d / "no/such/dir/x.mesh").string() + "'", d);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no/such/dir"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("nodes:"), std::string::npos) << "must fail before meshing:\n" << r.out;
  const CmdResult m =
      run("mesh from-surface '" + (d / "absent.off").string() + "' -o '" + (d / "x.mesh").string() + "'", d);
  EXPECT_EQ(m.code, 1) << m.out;
  EXPECT_NE(m.out.find("absent.off"), std::string::npos) << m.out;
}

TEST(CmdMesh, EllipsoidWritesReadableMeshesAndDelaunayRepeatsBitwise) {
  CF_REQUIRE_BINARY();
  const fs::path d = test::scratch_dir("cmd_mesh_out");
  const std::string common = "mesh ellipsoid --axes 1,0.8,0.6 --size 0.12 --algorithm delaunay --threads 1 -o ";
  const CmdResult r1 = run(common + "'" + (d / "a.mesh").string() + "'", d);
  ASSERT_EQ(r1.code, 0) << r1.out;
  for (const char* key : {"nodes: ", "surface: ", "volume: ", "analytic 4/3 pi abc", "quality: min dihedral",
                          "radius ratio min", "peak RSS", "PERFORMANCE "})
    EXPECT_NE(r1.out.find(key), std::string::npos) << key << "\n" << r1.out;
  const CmdResult r2 = run(common + "'" + (d / "b.mesh").string() + "'", d);
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_EQ(slurp(d / "a.mesh"), slurp(d / "b.mesh")) << "two Delaunay runs differ";

  TetMesh m = load_tet_mesh((d / "a.mesh").string());
  const double v = 4.0 / 3.0 * 3.14159265358979323846 * 0.48;
  EXPECT_NEAR(total_tet_volume(m), v, 0.03 * v);
  const TetSurface s = extract_surface(m);  // checks the written boundary triangles too
  EXPECT_EQ(check_closed_oriented_manifold(s.surface), "");

  const CmdResult rv = run(
      "mesh ellipsoid --axes 1,0.8,0.6 --size 0.15 --graded --core-size 0.3 -o '" + (d / "g.vtu").string() + "'", d);
  ASSERT_EQ(rv.code, 0) << rv.out;
  const TetMesh g = load_tet_mesh((d / "g.vtu").string());
  EXPECT_GT(g.num_tets(), 0);
  EXPECT_NE(rv.out.find("graded to 0.3"), std::string::npos) << rv.out;
}

TEST(CmdMesh, FromSurfaceKeepsTheDhcpSurface) {
  CF_REQUIRE_BINARY();
  CF_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  const fs::path d = test::scratch_dir("cmd_mesh_surface");
  const CmdResult r = run("mesh from-surface '" + path + "' -o '" + (d / "brain.mesh").string() + "'", d);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("surface: 1431 vertices, 2858 triangles"), std::string::npos) << r.out;
  const TetMesh m = load_tet_mesh((d / "brain.mesh").string());
  EXPECT_NEAR(total_tet_volume(m), 447786.0, 1.0);
}

TEST(CmdMesh, FromSurfaceSelfIntersectingFerretIsDataError) {
  CF_REQUIRE_BINARY();
  CF_REQUIRE_SHARED(path, "ferret_P0_smooth.off");
  const fs::path d = test::scratch_dir("cmd_mesh_ferret");
  const CmdResult r = run("mesh from-surface '" + path + "' -o '" + (d / "f.mesh").string() + "'", d);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("intersects itself"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("PLC Error:  A segment"), r.out.rfind("PLC Error:  A segment"))
      << "gmsh's own printout must be captured, only our message quotes it:\n"
      << r.out;
  EXPECT_FALSE(fs::exists(d / "f.mesh"));
}

// Requests that would never finish are refused before gmsh starts, with the predicted count,
// the bound and a size that fits: too many tets for a mesh file (exit 2), more memory than the
// limit (exit 1, kind "memory"); the same for `mesh from-surface --size`.
TEST(CmdMesh, HugeRequestsAreRefusedUpFrontWithTheNumbers) {
  CF_REQUIRE_BINARY();
  const fs::path d = test::scratch_dir("cmd_mesh_huge");
  const std::string out = " -o '" + (d / "x.mesh").string() + "'";
  const CmdResult r = run("mesh ellipsoid --axes 1,0.8,0.65 --size 0.001" + out, d);
  EXPECT_EQ(r.code, 2) << r.out;
  for (const char* key : {"--size 0.001 would give about 7.62e+09 tets", "more than 5e+08", "use --size >= 0.00248"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  const CmdResult g = run("mesh ellipsoid --axes 1,0.8,0.65 --size 0.0001 --graded --core-size 0.1" + out, d);
  EXPECT_EQ(g.code, 2) << g.out;
  EXPECT_NE(g.out.find("--core-size"), std::string::npos) << g.out;
  const std::string env = "env CORTEXFOLD_MEMORY_LIMIT=10M " + binary() + " ";
  const CmdResult mem = [&] {
    const fs::path log = d / "mem.txt";
    const int status = std::system(
        (env + "mesh ellipsoid --axes 1,0.8,0.65 --size 0.05" + out + " > '" + log.string() + "' 2>&1").c_str());
    CmdResult c;
    c.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    c.out = slurp(log);
    return c;
  }();
  EXPECT_EQ(mem.code, 1) << mem.out;
  for (const char* key : {"gmsh needs about", "CORTEXFOLD_MEMORY_LIMIT allows 10.0 MiB", "use --size >= 0.05"})
    EXPECT_NE(mem.out.find(key), std::string::npos) << key << "\n" << mem.out;
  const std::string surf = (test::test_data_dir() / "good" / "off_comments.off").string();
  const CmdResult s = run("mesh from-surface '" + surf + "' --size 0.0001" + out, d);
  EXPECT_EQ(s.code, 2) << s.out;
  EXPECT_NE(s.out.find("off_comments.off: --size 0.0001 would give about"), std::string::npos) << s.out;
  EXPECT_EQ(s.out.find("nodes:"), std::string::npos) << "must fail before meshing:\n" << s.out;
  EXPECT_FALSE(fs::exists(d / "x.mesh"));
}

}  // namespace
}  // namespace cf
