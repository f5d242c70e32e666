// The checkpoint file kind (host/output/checkpoint.hpp): a whole checkpoint round-trips bit for
// bit, a bare /checkpoint group reads back without total_steps and perturbation, and files that
// are not checkpoints or have mis-shaped state are refused naming the file.
#include "host/output/checkpoint.hpp"

#include <Eigen/LU>
#include <cmath>
#include <cstring>

#include "h5check_util.hpp"
#include "host/core/error.hpp"
#include "testutil.hpp"

namespace fs = std::filesystem;
using namespace cf;
using cf::h5::File;

namespace {

h5::CheckpointState state() {
  h5::CheckpointState s;
  s.t = 0.125 + 1e-17;
  s.step = 600;
  s.dt = 1.0 / 4800;
  s.num_nodes = 3;
  s.num_tets = 1;
  s.config_json = R"({"mechanics":{"K":5.0}})";
  return s;
}

std::vector<double> awkward(std::size_t n, double seed) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = std::sin(seed + static_cast<double>(i)) / 3.0;
  return v;
}

h5::SnapshotRecord snap(std::int64_t step) {
  h5::SnapshotRecord s;
  s.step = step;
  s.t = 0.01 * static_cast<double>(step);
  s.gi = 1.25;
  s.surface_positions = MatX3r::Constant(2, 3, 0.5 + static_cast<double>(step));
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST(H5Checkpoint, WholeCheckpointRoundTripsBitExactly) {
  const fs::path p = cf::test::scratch_dir("checkpoint_roundtrip") / "c.ckpt.h5";
  const auto x = awkward(9, 0.3), v = awkward(9, 1.7);
  h5::PerturbationRecord pr;
  pr.a = 1.04;
  pr.b = 0.98;
  pr.M = Eigen::Vector3d(1.04, 0.98, 1.0 / (1.04 * 0.98)).asDiagonal();
  pr.M_inv = pr.M.inverse();
  {
    File f = File::create(p);
    h5::write_checkpoint(f, state(), x, v, pr, 1500, {snap(0), snap(400)});
    f.commit();
  }
  const File f = File::open_read(p);
  const h5::CheckpointRecord r = h5::read_checkpoint(f);
  const h5::CheckpointState w = state();
  EXPECT_EQ(std::memcmp(&r.state.t, &w.t, sizeof w.t), 0);
  EXPECT_EQ(r.state.step, 600);
  EXPECT_EQ(r.state.dt, w.dt);
  EXPECT_EQ(r.state.num_nodes, 3);
  EXPECT_EQ(r.state.num_tets, 1);
  EXPECT_EQ(r.state.config_json, w.config_json);
  EXPECT_TRUE(same_bits(r.x, x));
  EXPECT_TRUE(same_bits(r.v, v));
  ASSERT_TRUE(r.total_steps.has_value());
  EXPECT_EQ(*r.total_steps, 1500);
  ASSERT_TRUE(r.perturbation.has_value());
  EXPECT_EQ(r.perturbation->a, 1.04);
  EXPECT_TRUE(r.perturbation->M_inv == pr.M_inv);
  ASSERT_EQ(r.snapshots.size(), 2u);
  EXPECT_EQ(r.snapshots[1].step, 400);
  EXPECT_TRUE(r.snapshots[1].surface_positions == snap(400).surface_positions);
  // The documented layout (docs/hdf5-schema.md §4).
  EXPECT_EQ(f.dims("/checkpoint/x"), (std::vector<hsize_t>{3, 3}));
  EXPECT_EQ(f.attr_int("/checkpoint", "total_steps"), 1500);
  EXPECT_EQ(f.attr_string("/checkpoint", "config_json"), w.config_json);
  EXPECT_TRUE(f.exists("/perturbation/M_inv"));
  EXPECT_TRUE(f.exists("/snapshots/000400"));
  if (cf::test::have_h5check()) {
    std::string out;
    EXPECT_EQ(cf::test::h5check_schema(p, &out), 0) << out;
    EXPECT_NE(out.find("kind checkpoint"), std::string::npos) << out;
  }
}

TEST(H5Checkpoint, BareStateGroupHasNoTotalStepsNorPerturbation) {
  const fs::path p = cf::test::scratch_dir("checkpoint_bare") / "c.h5";
  {
    File f = File::create(p);
    h5::write_checkpoint_state(f, state(), awkward(9, 0), awkward(9, 1));
    f.commit();
  }
  const h5::CheckpointRecord r = h5::read_checkpoint(File::open_read(p));
  EXPECT_FALSE(r.total_steps.has_value());
  EXPECT_FALSE(r.perturbation.has_value());
  EXPECT_TRUE(r.snapshots.empty());
  EXPECT_TRUE(same_bits(r.v, awkward(9, 1)));
}

TEST(H5Checkpoint, NotACheckpointAndWrongShapesAreRefusedNamingTheFile) {
  const fs::path dir = cf::test::scratch_dir("checkpoint_bad");
  {
    File f = File::create(dir / "other.h5");
    h5::write_provenance(f, "x", 1);
    f.commit();
  }
  try {
    h5::read_checkpoint_state(File::open_read(dir / "other.h5"));
    FAIL() << "no DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "not-a-checkpoint");
    EXPECT_NE(std::string(e.what()).find("other.h5: no /checkpoint group"), std::string::npos) << e.what();
  }
  {
    File f = File::create(dir / "short.h5");
    h5::write_checkpoint_state(f, state(), awkward(9, 0), awkward(9, 1));
    f.write("/checkpoint/v", awkward(6, 1), {2, 3});  // 2 rows for num_nodes = 3
    f.commit();
  }
  try {
    h5::read_checkpoint_state(File::open_read(dir / "short.h5"));
    FAIL() << "no DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), "checkpoint-mismatch");
    EXPECT_NE(std::string(e.what()).find("short.h5: /checkpoint/x or /checkpoint/v has the wrong shape"),
              std::string::npos)
        << e.what();
  }
}

TEST(H5Checkpoint, RunIdentityIsWrittenByTheWholeFileOnly) {
  const fs::path dir = cf::test::scratch_dir("checkpoint_identity");
  h5::CheckpointState s = state();
  s.identity = h5::RunIdentityRecord{"fedcba9876543210", R"({"run.steps":"1500"})"};
  {
    File f = File::create(dir / "c.ckpt.h5");
    h5::write_checkpoint(f, s, awkward(9, 0), awkward(9, 1), h5::PerturbationRecord{}, 1500, {snap(0)});
    f.commit();
  }
  const File f = File::open_read(dir / "c.ckpt.h5");
  EXPECT_EQ(h5::read_checkpoint(f).state.identity, s.identity);
  EXPECT_EQ(h5::read_checkpoint_state(f).state.identity, s.identity);
  EXPECT_EQ(f.attr_string("/", "run_hash"), "fedcba9876543210");
  EXPECT_FALSE(f.has_attr("/checkpoint", "run_hash"));
  {
    File g = File::create(dir / "bare.h5");
    h5::write_checkpoint_state(g, s, awkward(9, 0), awkward(9, 1));
    g.commit();
  }
  EXPECT_FALSE(h5::read_checkpoint_state(File::open_read(dir / "bare.h5")).state.identity.has_value());
}
