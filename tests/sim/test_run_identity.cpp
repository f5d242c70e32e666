// The run identity names everything that changes a run's bits; run lengths and perturbations
// that cannot be run are refused with the numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cube_mesh.hpp"
#include "host/core/error.hpp"
#include "host/mesh/normalize.hpp"
#include "host/sim/run.hpp"
#include "host/sim/run_identity.hpp"
#include "host/sim/sim_config.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

RunSpec base_spec() {
  RunSpec s;
  s.mesh = test::kuhn_cube(2);
  s.mesh.tet_domain.assign(static_cast<size_t>(s.mesh.num_tets()), 0);
  s.mesh.reset_input_ids();
  s.norm = normalize_mesh(s.mesh);
  s.cfg.solver.a = 0.25;
  s.perturb_a = 1.04;
  s.perturb_b = 0.98;
  s.steps = 100;
  s.snapshot_steps = {50};
  return s;
}

// The keys that differ between the base spec and the one `edit` makes.
std::string difference(void (*edit)(RunSpec&)) {
  RunSpec a = base_spec(), b = base_spec();
  edit(b);
  const RunIdentity ia = run_identity(a), ib = run_identity(b);
  EXPECT_NE(ia.hash(), ib.hash());
  return describe_identity_difference(ia, ib, "old", "new");
}

TEST(RunIdentity, SameInputsSameHash) {
  const RunIdentity a = run_identity(base_spec()), b = run_identity(base_spec());
  EXPECT_EQ(a.hash(), b.hash());
  EXPECT_EQ(a.hash().size(), 16u);
  EXPECT_EQ(describe_identity_difference(a, b, "x", "y"), "");
  // Not part of the identity: the checkpoint schedule, labels, the command line.
  RunSpec c = base_spec();
  c.checkpoint_every = 7;
  c.label = "member 3";
  c.command_line = "other";
  c.config_toml = "# comment";
  EXPECT_EQ(run_identity(c).hash(), a.hash());
  // Snapshots given in another order or with 0 and the end repeated: the same schedule.
  c.snapshot_steps = {100, 50, 0, 50};
  EXPECT_EQ(run_identity(c).hash(), a.hash());
}

TEST(RunIdentity, EveryInputThatChangesTheBitsIsNamed) {
  EXPECT_EQ(difference([](RunSpec& s) { s.cfg.solver.growth.alpha1 = 1.85; }),
            "config.growth.alpha1 (1.829 in old, 1.85 in new)");
  EXPECT_EQ(difference([](RunSpec& s) { s.steps = 200; }),
            "run.steps (100 in old, 200 in new), run.snapshot_steps (0,50,100 in old, 0,50,200 in new)");
  EXPECT_EQ(difference([](RunSpec& s) { s.snapshot_steps = {60}; }),
            "run.snapshot_steps (0,50,100 in old, 0,60,100 in new)");
  EXPECT_EQ(difference([](RunSpec& s) { s.perturb_a = 1.05; }), "perturbation.a (1.04 in old, 1.05 in new)");
  EXPECT_EQ(difference([](RunSpec& s) { s.snapshot_nodes = true; }), "run.snapshot_nodes (false in old, true in new)");
  EXPECT_NE(difference([](RunSpec& s) { s.cfg.solver.dt = 1e-4; }).find("config.derived.dt"), std::string::npos);
  // one node moved by one ulp, one tet's domain, the node order
  EXPECT_EQ(difference([](RunSpec& s) {
              s.mesh.nodes(3, 1) = std::nextafter(s.mesh.nodes(3, 1), 2.0);
            }).rfind("mesh.nodes (", 0),
            0u);
  EXPECT_EQ(difference([](RunSpec& s) { s.mesh.tet_domain[0] = 1; }).rfind("mesh.tet_domain (", 0), 0u);
  EXPECT_NE(difference([](RunSpec& s) { std::swap(s.mesh.tets(0, 0), s.mesh.tets(0, 1)); }).find("mesh.tets"),
            std::string::npos);
  // A key present on one side only.
  RunIdentity a = run_identity(base_spec()), b = a;
  b.entries.emplace_back("run.threads", "4");
  EXPECT_EQ(describe_identity_difference(a, b, "old", "new"), "run.threads (absent in old, 4 in new)");
}

TEST(RunIdentity, JsonRoundTripAndStoredInFiles) {
  const RunIdentity a = run_identity(base_spec());
  const RunIdentity b = RunIdentity::from_json(a.to_json(), "test");
  EXPECT_EQ(a.entries, b.entries);
  EXPECT_THROW(RunIdentity::from_json("[1]", "test"), DataError);
  EXPECT_THROW(RunIdentity::from_json("{\"k\": 1}", "test"), DataError);
  EXPECT_THROW(RunIdentity::from_json("not json", "test"), DataError);
  const auto dir = test::scratch_dir("run_identity");
  {
    auto f = h5::File::create(dir / "id.h5");
    h5::write_run_identity(f, a.record());
    f.commit();
  }
  const auto f = h5::File::open_read(dir / "id.h5");
  const auto back = stored_run_identity(f);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->hash(), a.hash());
  EXPECT_EQ(f.attr_string("/", "run_hash"), a.hash());
  {
    auto g = h5::File::create(dir / "none.h5");
    g.commit();
  }
  EXPECT_FALSE(stored_run_identity(h5::File::open_read(dir / "none.h5")).has_value());
}

TEST(RunLength, StepsFromTimeNeverOverflow) {
  EXPECT_EQ(steps_to_time(0.1, 1e-3, "--t-end"), 100);
  EXPECT_THROW(steps_to_time(1e308, 1e-4, "--t-end"), UsageError);
  EXPECT_THROW(steps_to_time(1.0, 1e-300, "--t-end"), UsageError);
  EXPECT_THROW(steps_to_time(std::numeric_limits<double>::quiet_NaN(), 1e-3, "--t-end"), UsageError);
  EXPECT_THROW(steps_to_time(std::numeric_limits<double>::infinity(), 1e-3, "--t-end"), UsageError);
  EXPECT_THROW(steps_to_time(-1, 1e-3, "--t-end"), UsageError);
  try {
    steps_to_time(1.0, 1e-300, "--t-end");
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("1e+300 steps"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(check_run_length(100000, 5'000'000, 1e-5));
  EXPECT_THROW(check_run_length(kMaxRunSteps + 1, 10, 1e-5), UsageError);
  try {
    check_run_length(100'000'000, 50'000'000, 1e-5);  // 5e15 tet-steps
    FAIL() << "5e15 tet-steps accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("5e+15 tet-steps"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("CPU-years"), std::string::npos) << e.what();
  }
}

TEST(RunLength, SnapshotsAfterTheEndAndAbsurdPerturbationsRefused) {
  EXPECT_EQ(resolve_snapshot_steps({50, 100}, 100), (std::vector<long long>{0, 50, 100}));
  EXPECT_THROW(resolve_snapshot_steps({101}, 100), UsageError);
  EXPECT_THROW(resolve_snapshot_steps({-1}, 100), UsageError);
  EXPECT_NO_THROW(perturbation_matrix(0.9, 1.1));
  EXPECT_THROW(perturbation_matrix(1e200, 1e200), UsageError);
  EXPECT_THROW(perturbation_matrix(1e-200, 1), UsageError);
  EXPECT_THROW(perturbation_matrix(1e-2, 1e-2), UsageError);  // 1/(ab) = 1e4
  EXPECT_THROW(perturbation_matrix(std::numeric_limits<double>::quiet_NaN(), 1), UsageError);
}

}  // namespace
}  // namespace cf
