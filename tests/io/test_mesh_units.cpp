// Length-unit records in tet mesh files (host/io/mesh_io_units.hpp): written into Medit and
// VTU files by record_mesh_units and found by mesh_file_units, the mesh reading back unchanged;
// a Gmsh $Comments record skipped by the reader; none in Netgen files; a record of an unknown
// unit refused naming the line. And the input-frame XDMF view (host/io/xdmf.hpp): its Function
// constants are c and s R at 17 digits, one HyperSlab per non-zero coefficient.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "host/core/error.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/mesh_io_units.hpp"
#include "host/io/xdmf.hpp"
#include "host/io/xdmf_physical.hpp"
#include "testutil.hpp"

using namespace cf;
namespace fs = std::filesystem;

namespace {

TetMesh units_two_tets() {
  TetMesh m;
  m.nodes.resize(5, 3);
  m.nodes << 12.5, -7.25, 40.1, 13.5, -7.25, 40.1, 12.5, -6.25, 40.1, 12.5, -7.25, 41.1 + 1e-9, 12.5, -7.25, 39.1;
  m.tets.resize(2, 4);
  m.tets << 0, 1, 2, 3, 0, 2, 1, 4;
  m.tet_domain = {1, 1};
  m.reset_input_ids();
  return m;
}

std::string units_slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(MeshUnits, MeditAndVtuRecordTheUnitAndStillRead) {
  const auto dir = cf::test::scratch_dir("mesh_units_rw");
  for (auto [fmt, name] : {std::pair{MeshFormat::Medit, "m.mesh"}, std::pair{MeshFormat::Vtu, "m.vtu"}}) {
    const std::string path = (dir / name).string();
    write_tet_mesh(units_two_tets(), path, fmt);
    EXPECT_EQ(mesh_file_units(path), "") << name;
    ASSERT_TRUE(record_mesh_units(path, fmt, "mm")) << name;
    EXPECT_EQ(mesh_file_units(path), "mm") << name;
    const TetMesh back = read_tet_mesh(path);
    EXPECT_EQ(back.nodes, units_two_tets().nodes) << name;
    EXPECT_EQ(back.tets, units_two_tets().tets) << name;
  }
  EXPECT_EQ(units_slurp(dir / "m.mesh").rfind("# cortexfold-length-unit: mm\n", 0), 0u);
  EXPECT_NE(units_slurp(dir / "m.vtu").find("?>\n<!-- cortexfold-length-unit: mm -->\n<VTKFile"), std::string::npos);
  EXPECT_THROW(record_mesh_units((dir / "m.vtu").string(), MeshFormat::Vtu, "inch"), std::invalid_argument);
}

TEST(MeshUnits, NetgenCarriesNone) {
  const auto dir = cf::test::scratch_dir("mesh_units_netgen");
  const std::string path = (dir / "n.mesh").string();
  write_tet_mesh(units_two_tets(), path, MeshFormat::Netgen);
  const std::string before = units_slurp(path);
  EXPECT_FALSE(record_mesh_units(path, MeshFormat::Netgen, "mm"));
  EXPECT_EQ(units_slurp(path), before);
  EXPECT_EQ(mesh_file_units(path), "");
  EXPECT_FALSE(mesh_format_records_units(MeshFormat::Netgen));
}

TEST(MeshUnits, GmshCommentsSectionIsSkippedAndFound) {
  const auto dir = cf::test::scratch_dir("mesh_units_gmsh");
  const std::string path = (dir / "g.msh").string();
  {
    std::ofstream o(path);
    o << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n"
         "$Elements\n1\n1 4 2 1 1 1 2 3 4\n$EndElements\n";
  }
  ASSERT_TRUE(record_mesh_units(path, MeshFormat::Gmsh, "um"));
  EXPECT_NE(units_slurp(path).find("$EndMeshFormat\n$Comments\ncortexfold-length-unit: um\n$EndComments\n$Nodes"),
            std::string::npos);
  EXPECT_EQ(mesh_file_units(path), "um");
  EXPECT_EQ(read_tet_mesh(path).num_tets(), 1);
}

TEST(MeshUnits, UnknownUnitRefusedWithItsLine) {
  const auto dir = cf::test::scratch_dir("mesh_units_bad");
  const std::string path = (dir / "b.mesh").string();
  {
    std::ofstream o(path);
    o << "MeshVersionFormatted 2\n# cortexfold-length-unit: furlong\nDimension 3\n";
  }
  try {
    (void)mesh_file_units(path);
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "bad-format");
    EXPECT_NE(std::string(e.what()).find("b.mesh:2: cortexfold-length-unit: 'furlong'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(mesh_file_units((dir / "missing.mesh").string()), "");
}

TEST(XdmfInputFrame, FunctionConstantsAreCentreAndScaledRotation) {
  const auto dir = cf::test::scratch_dir("xdmf_input_frame");
  XdmfEntity e{"surface", {0.0, 0.5}, {}};
  for (int k = 0; k < 2; ++k) {
    XdmfGrid g;
    g.topology = {"/mesh/surface/triangles_local", {2, 3}, true};
    g.geometry = {"/snapshots/00000" + std::to_string(k) + "/surface_positions", {4, 3}, false};
    e.steps.push_back(g);
  }
  Normalization n;
  n.center = Eigen::Vector3d(12.25, -30.5, 0.1);
  n.scale = 55.000000000000007;
  n.rotation << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // a quarter turn about z
  write_xdmf_input_frame(dir / "run.physical.xdmf", dir / "run.h5", {e}, "test", xdmf_input_frame(n));
  const std::string x = units_slurp(dir / "run.physical.xdmf");
  EXPECT_NE(x.find("<Xdmf Version=\"2.0\""), std::string::npos);
  EXPECT_EQ(x.find("GeometryType=\"XYZ\""), std::string::npos);
  // x = 12.25 - s y', y = -30.5 + s x', z = 0.1 + s z': one column each.
  const std::regex fn(
      R"(<DataItem ItemType="Function" Function="\$0\+\$1\*\$2" Dimensions="4"><!-- run\.h5:/snapshots/00000([01])/surface_positions -->)");
  EXPECT_EQ(std::distance(std::sregex_iterator(x.begin(), x.end(), fn), std::sregex_iterator()), 6);
  EXPECT_NE(x.find(">12.25</DataItem>"), std::string::npos);
  EXPECT_NE(x.find(">-55.000000000000007</DataItem>"), std::string::npos);
  EXPECT_NE(x.find(">0.10000000000000001</DataItem>"), std::string::npos);
  EXPECT_NE(x.find(">0 1 1 1 4 1</DataItem>"), std::string::npos);  // column y' for x
  EXPECT_NE(x.find(">0 0 1 1 4 1</DataItem>"), std::string::npos);  // column x' for y
  // A geometry that is not #points x 3 is refused.
  e.steps[0].geometry.dims = {4};
  EXPECT_THROW(write_xdmf_input_frame(dir / "bad.xdmf", dir / "run.h5", {e}, "test", xdmf_input_frame(n)),
               std::invalid_argument);
}
