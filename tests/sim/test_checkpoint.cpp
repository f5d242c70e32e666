// A run resumed from a checkpoint reproduces the uninterrupted run bit for bit.
#include <gtest/gtest.h>

#include <cstring>

#include "host/core/error.hpp"
#include "host/io/mesh_io.hpp"
#include "host/mesh/normalize.hpp"
#include "host/mesh/reorder.hpp"
#include "host/sim/checkpoint.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

TEST(Checkpoint, ResumeIsBitExact) {
  CF_REQUIRE_SHARED(path, "dhcp_fetal_brain.mesh");
  TetMesh m = load_tet_mesh(path);
  normalize_mesh(m);
  reorder_for_locality(m);
  SimConfig cfg;
  cfg.solver.dt_factor = 0.2;
  cfg.solver.contact.hs_factor = 0.2002;  // rebuild threshold 1e-4 a: lists rebuilt during the run
  const auto dir = test::scratch_dir("checkpoint");
  Simulation a(m, cfg);
  a.step(30);
  write_checkpoint(dir / "ck.h5", a);
  a.step(30);
  Simulation b(m, cfg);
  read_checkpoint(dir / "ck.h5", b);
  EXPECT_EQ(b.step_count(), 30);
  b.step(30);
  EXPECT_EQ(b.step_count(), 60);
  EXPECT_GT(a.solver().contact().num_rebuilds(), 3);
  EXPECT_EQ(a.time(), b.time());
  ASSERT_EQ(a.solver().x().size(), b.solver().x().size());
  EXPECT_EQ(std::memcmp(a.solver().x().data(), b.solver().x().data(), a.solver().x().size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.solver().v().data(), b.solver().v().data(), a.solver().v().size() * sizeof(double)), 0);
  // a different configuration is refused
  SimConfig other = cfg;
  other.solver.dt_factor = 0.1;
  Simulation c(m, other);
  EXPECT_THROW(read_checkpoint(dir / "ck.h5", c), DataError);
}

}  // namespace
}  // namespace cf
