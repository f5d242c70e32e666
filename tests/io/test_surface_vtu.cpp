// write_surface_vtu (host/io/vtu.hpp): the exact ASCII VTU of a one-triangle surface with one
// scalar and one vector field; fields of the wrong length are skipped.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "host/io/vtu.hpp"
#include "testutil.hpp"

using namespace cf;

TEST(SurfaceVtu, WritesTheExactAsciiLayout) {
  SurfaceMesh s;
  s.V.resize(3, 3);
  s.V << 0.0, 0.0, 0.0,  //
      1.0, 0.0, 0.0,     //
      0.0, 1.0 / 3.0, -2.5;
  s.F.resize(1, 3);
  s.F << 0, 1, 2;
  MatX3r n(3, 3);
  n << 0, 0, 1, 0, 0, 1, 0, 0, 1;
  const auto path = cf::test::scratch_dir("surface_vtu") / "s.vtu";
  write_surface_vtu(s, path.string(), {{"a", Eigen::Vector3d(0.5, -1.0, 1e-300)}, {"short", Eigen::Vector2d(1, 2)}},
                    {{"normal", n}});
  std::ifstream in(path);
  std::stringstream got;
  got << in.rdbuf();
  const std::string want =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "<UnstructuredGrid>\n<Piece NumberOfPoints=\"3\" NumberOfCells=\"1\">\n"
      "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
      "0 0 0\n1 0 0\n0 0.33333333333333331 -2.5\n"
      "</DataArray></Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n"
      "0 1 2\n"
      "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n3\n"
      "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n5\n"
      "</DataArray>\n</Cells>\n<PointData>\n"
      "<DataArray type=\"Float64\" Name=\"a\" format=\"ascii\">\n0.5\n-1\n1e-300\n</DataArray>\n"
      "<DataArray type=\"Float64\" Name=\"normal\" NumberOfComponents=\"3\" format=\"ascii\">\n"
      "0 0 1\n0 0 1\n0 0 1\n</DataArray>\n"
      "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  EXPECT_EQ(got.str(), want);
}
