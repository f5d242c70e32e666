// The input frame recorded with the normalisation (result.hpp write_input_frame /
// read_input_frame): rotation, input file and its unit round-trip; a file without the record
// reads as R = I, unit "unknown", file = /mesh@source; the unit follows the input's format.
#include <gtest/gtest.h>

#include "host/mesh/normalize.hpp"
#include "host/output/result.hpp"
#include "testutil.hpp"

using namespace cf;
using cf::h5::File;

namespace {

TetMesh tiny(const std::string& source) {
  TetMesh m;
  m.nodes.resize(4, 3);
  m.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.tets.resize(1, 4);
  m.tets << 0, 1, 2, 3;
  m.tet_domain = {1};
  m.node_input_id = {0, 1, 2, 3};
  m.tet_input_id = {0};
  m.source = source;
  return m;
}

}  // namespace

TEST(ResultFrame, RecordRoundTripsAndOlderFilesReadAsDefaults) {
  const auto dir = cf::test::scratch_dir("result_frame");
  Normalization n;
  n.center = Eigen::Vector3d(12.5, -7.25, 40.0);
  n.scale = 30.0;
  {
    File f = File::create(dir / "with.h5");
    h5::write_mesh_group(f, tiny("sub-01/lh.white.surf.gii"), n, nullptr);
    h5::write_input_frame(f, n, "sub-01/lh.white.surf.gii");
    f.commit();
  }
  {
    File f = File::open_read(dir / "with.h5");
    Normalization r;
    r.rotation(0, 1) = 5;  // overwritten by the reader
    const h5::InputFrame fr = h5::read_input_frame(f, &r);
    EXPECT_EQ(fr.file, "sub-01/lh.white.surf.gii");
    EXPECT_EQ(fr.units, "mm");
    EXPECT_TRUE(r.rotation == Eigen::Matrix3d::Identity());
  }
  {
    File f = File::create(dir / "older.h5");
    h5::write_mesh_group(f, tiny("brain.mesh"), n, nullptr);
    f.commit();
  }
  File f = File::open_read(dir / "older.h5");
  Normalization r;
  r.rotation(2, 2) = -1;
  const h5::InputFrame fr = h5::read_input_frame(f, &r);
  EXPECT_EQ(fr.file, "brain.mesh");
  EXPECT_EQ(fr.units, "unknown");
  EXPECT_TRUE(r.rotation == Eigen::Matrix3d::Identity());
}

TEST(ResultFrame, UnitsFollowTheInputFormatAndPositionsMapBack) {
  EXPECT_EQ(input_length_units("a/lh.pial"), "mm");
  EXPECT_EQ(input_length_units("rh.white"), "mm");
  EXPECT_EQ(input_length_units("x/fetal.surf.gii"), "mm");
  EXPECT_EQ(input_length_units("lh.mesh"), "unknown");
  EXPECT_EQ(input_length_units("brain.msh"), "unknown");
  EXPECT_EQ(input_length_units("ellipsoid.vtu"), "unknown");
  TetMesh m = tiny("t.mesh");
  m.nodes *= 30.0;
  m.nodes.col(0).array() += 12.5;
  const MatX3r x = m.nodes;
  const Normalization n = normalize_mesh(m);
  EXPECT_TRUE(n.rotation == Eigen::Matrix3d::Identity());
  MatX3r back = m.nodes;
  denormalize_positions(back, n);
  EXPECT_LE((back - x).cwiseAbs().maxCoeff(), 1e-12 * 30.0);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    EXPECT_LE((n.to_input(m.nodes.row(i).transpose()) - x.row(i).transpose()).norm(), 1e-12 * 30.0);
}
