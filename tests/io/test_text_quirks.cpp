// Text-file quirks every reader handles alike: a leading UTF-8 byte-order mark is accepted (the
// file reads exactly as without it), CR-only line ends are refused naming line 1 (the
// bad-input corpus holds those), and non-regular files are refused before they are opened.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "host/core/error.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/surface_io.hpp"
#include "io_test_paths.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path with_bom(const fs::path& src, const fs::path& dir) {
  const fs::path dst = dir / ("bom_" + src.filename().string());
  std::ofstream(dst, std::ios::binary) << "\xEF\xBB\xBF" << slurp(src);
  return dst;
}

TEST(TextQuirks, ByteOrderMarkIsAcceptedByEveryTextReader) {
  const fs::path dir = test::scratch_dir("io_bom");
  const fs::path good = test::io_test_data_dir() / "good";
  for (const char* name :
       {"netgen_crlf.mesh", "medit_crlf.mesh", "gmsh_box_v22.msh", "gmsh_box_v41.msh", "vtu_vtk_style_base64.vtu"}) {
    SCOPED_TRACE(name);
    const TetMesh a = load_tet_mesh((good / name).string());
    const TetMesh b = load_tet_mesh(with_bom(good / name, dir).string());
    EXPECT_EQ(a.nodes, b.nodes);
    EXPECT_EQ(a.tets, b.tets);
  }
  for (const char* name :
       {"off_comments.off", "stl_ascii_tet.stl", "ply_ascii_extra.ply", "gifti_nibabel_ascii.surf.gii"}) {
    SCOPED_TRACE(name);
    const SurfaceMesh a = read_surface((good / name).string());
    const SurfaceMesh b = read_surface(with_bom(good / name, dir).string());
    EXPECT_EQ(a.V, b.V);
    EXPECT_EQ(a.F, b.F);
  }
}

TEST(TextQuirks, FifoDirectoryAndDeviceAreRefusedWithoutBlocking) {
  const fs::path dir = test::scratch_dir("io_fifo");
  const fs::path fifo = dir / "pipe.off", fifo_mesh = dir / "pipe.mesh";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  ASSERT_EQ(mkfifo(fifo_mesh.c_str(), 0600), 0);
  fs::create_directory(dir / "folder.off");
  const auto t0 = std::chrono::steady_clock::now();
  const auto expect_refused = [](auto&& read, const std::string& path, const std::string& what) {
    try {
      read(path);
      ADD_FAILURE() << path << " accepted";
    } catch (const IoError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(path + ": ", 0), 0u) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
      EXPECT_NE(m.find("not a regular file"), std::string::npos) << m;
    }
  };
  const auto surf = [](const std::string& p) { (void)read_surface(p); };
  const auto tet = [](const std::string& p) { (void)load_tet_mesh(p); };
  expect_refused(surf, fifo.string(), "a FIFO (named pipe)");
  expect_refused(tet, fifo_mesh.string(), "a FIFO (named pipe)");
  expect_refused(surf, (dir / "folder.off").string(), "a directory");
  expect_refused(surf, "/dev/zero", "a character device");
  expect_refused(tet, "/dev/null", "a character device");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

}  // namespace
}  // namespace cf
