// [[grid.axis]] sweeps: parsing, validation, member names and order, the reference member.
#include <gtest/gtest.h>

#include <cmath>

#include "host/core/error.hpp"
#include "host/study/grid.hpp"
#include "host/study/member_identity.hpp"
#include "host/study/study.hpp"

namespace cf {
namespace {

const std::string kMesh = "[mesh.generate]\nsize = 0.1\n";

StudyConfig parse(const std::string& grid) { return parse_study_config(kMesh + grid, "s.toml", "."); }

std::string usage_error(const std::string& grid) {
  try {
    parse(grid);
  } catch (const UsageError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << grid;
  return "";
}

void expect_error(const std::string& grid, const std::string& fragment) {
  const std::string what = usage_error(grid);
  EXPECT_NE(what.find(fragment), std::string::npos) << "message: " << what;
}

TEST(GridAxes, OneModelKeyAxisFromARangeWithTheBaseValueAsReference) {
  const StudyConfig c = parse("[[grid.axis]]\nkey = \"growth.H0\"\nrange = [0.03, 0.054, 0.006]\n");
  ASSERT_EQ(c.grid.axes.size(), 1u);
  EXPECT_EQ(c.grid.axes[0].values, (std::vector<double>{0.03, 0.036, 0.042, 0.048, 0.054}));
  EXPECT_FALSE(c.grid.is_ab());
  const auto m = c.grid.members();
  ASSERT_EQ(m.size(), 5u);
  EXPECT_EQ(m[2].name(), "H0=0.042");
  ASSERT_EQ(m[2].params.size(), 1u);
  EXPECT_EQ(m[2].params[0].first, "growth.H0");
  EXPECT_EQ(m[2].a, 1.0);
  EXPECT_EQ(c.grid.reference_index(), 2);  // growth.H0 = 0.042 is the model's default
  EXPECT_EQ(c.grid.shape(), (std::vector<size_t>{5}));
}

TEST(GridAxes, ProductIsRowMajorOverTheAxesWithTheLastFastest) {
  const StudyConfig c = parse(
      "[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.03, 0.042]\n"
      "[[grid.axis]]\nkey = \"a\"\nvalues = [0.9, 1.0, 1.1]\n"
      "[[grid.axis]]\nkey = \"mechanics.mu_white\"\nvalues = [1.167, 2.0]\n");
  EXPECT_EQ(c.grid.size(), 12);
  EXPECT_EQ(c.grid.shape(), (std::vector<size_t>{2, 3, 2}));
  const auto m = c.grid.members();
  EXPECT_EQ(m[0].name(), "H0=0.03_a=0.9_mu_white=1.167");
  EXPECT_EQ(m[7].name(), "H0=0.042_a=0.9_mu_white=2");
  EXPECT_EQ(m[7].pos, (std::vector<int>{1, 0, 1}));
  EXPECT_DOUBLE_EQ(m[7].a, 0.9);
  EXPECT_EQ(m[7].ia, 0);
  // reference: H0 = 0.042, a = 1, mu_white = 1.167 (the base config's values)
  EXPECT_EQ(c.grid.reference_index(), 8);
}

TEST(GridAxes, ZipPairsTheAxesValueByValue) {
  const StudyConfig c = parse(
      "[grid]\ncombine = \"zip\"\n"
      "[[grid.axis]]\nkey = \"growth.alpha1\"\nvalues = [1.5, 1.829, 2.2]\n"
      "[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.03, 0.042, 0.05]\n");
  EXPECT_EQ(c.grid.size(), 3);
  EXPECT_EQ(c.grid.shape(), (std::vector<size_t>{3}));
  EXPECT_EQ(c.grid.members()[2].name(), "alpha1=2.2_H0=0.05");
  EXPECT_EQ(c.grid.reference_index(), 1);
}

TEST(GridAxes, ReferenceNamedInTheConfigQuotedOrDotted) {
  const std::string axes =
      "[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.03, 0.06]\n[[grid.axis]]\nkey = \"b\"\nvalues = [1.0, "
      "1.1]\n";
  EXPECT_EQ(parse(axes + "[grid.reference]\n\"growth.H0\" = 0.06\nb = 1.1\n").grid.reference_index(), 3);
  EXPECT_EQ(parse(axes + "[grid.reference]\ngrowth.H0 = 0.03\n").grid.reference_index(), 0);
}

TEST(GridAxes, ABAxesAreTheSeedStudyWithItsNamesAndReference) {
  const StudyConfig n = parse(
      "[[grid.axis]]\nkey = \"a\"\nrange = [0.9, 1.1, 0.1]\n[[grid.axis]]\nkey = \"perturbation.b\"\nrange = [0.9, "
      "1.1, 0.1]\n");
  const StudyConfig o = parse("[grid]\na = [0.9, 1.1, 0.1]\nb = [0.9, 1.1, 0.1]\n");
  EXPECT_TRUE(n.grid.is_ab());
  EXPECT_EQ(n.grid.a.values, o.grid.a.values);
  EXPECT_EQ(n.grid.b.values, o.grid.b.values);
  const auto mn = n.grid.members(), mo = o.grid.members();
  ASSERT_EQ(mn.size(), mo.size());
  for (size_t i = 0; i < mn.size(); ++i) {
    EXPECT_EQ(mn[i].name(), mo[i].name());
    EXPECT_EQ(mn[i].a, mo[i].a);
    EXPECT_EQ(mn[i].b, mo[i].b);
  }
  EXPECT_EQ(mn[3].name(), "a1.0000_b0.9000");
  EXPECT_EQ(n.grid.reference_index(), o.grid.reference_index());
  EXPECT_EQ(o.grid.all_axes().size(), 2u);
}

TEST(GridAxes, UnknownKeyIsNamedWithTheClosestKnownOne) {
  expect_error("[[grid.axis]]\nkey = \"growth.h0\"\nvalues = [0.03]\n",
               "s.toml:4: grid.axis[0].key: unknown key 'growth.h0'; did you mean 'growth.H0'?");
  expect_error("[[grid.axis]]\nkey = \"mechanics.mu_whte\"\nvalues = [1]\n", "did you mean 'mechanics.mu_white'?");
  expect_error("[[grid.axis]]\nkey = \"growth.mode\"\nvalues = [1]\n", "'growth.mode' is not a number key");
  expect_error("[[grid.axis]]\nkey = \"perturbation\"\nvalues = [1]\n", "two axes: key = \"a\" and key = \"b\"");
}

TEST(GridAxes, BadValuesAreRefusedAsSimulateRefusesThem) {
  expect_error("[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.03, -0.01]\n",
               "s.toml:5: grid.axis[0].values: growth.H0 = -0.01 is refused by the model config");
  expect_error("[[grid.axis]]\nkey = \"a\"\nvalues = [1.0, 3.0]\n", "a = 3 is outside [0.5, 2]");
  expect_error("[[grid.axis]]\nkey = \"solver.block_size\"\nvalues = [1024, 1500.5]\n", "is an integer key");
  expect_error("[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.03, 0.03]\n", "appears twice");
  expect_error("[[grid.axis]]\nkey = \"growth.H0\"\n", "give the axis values = [v1, v2, ...] or range");
  expect_error("[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.042]\nrange = [0.03, 0.05, 0.01]\n", "one of them");
  expect_error("[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.042]\nstep = 2\n", "grid.axis[0].step: unknown key");
  // keys checked together: hs_factor must stay above hc_factor (0.2 by default)
  expect_error(
      "[grid]\ncombine = \"zip\"\n[[grid.axis]]\nkey = \"contact.hs_factor\"\nvalues = [0.6, 0.3]\n"
      "[[grid.axis]]\nkey = \"contact.hc_factor\"\nvalues = [0.2, 0.4]\n",
      "member hs_factor=0.3_hc_factor=0.4: the model config refuses its values together");
}

TEST(GridAxes, ReferenceNotOnTheGridIsRefused) {
  expect_error("[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.03, 0.06]\n",
               "the reference member (growth.H0 = 0.042) is not a grid point");
  expect_error("[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.03, 0.06]\n[grid.reference]\n\"growth.H0\" = 0.05\n",
               "s.toml:7: grid.reference.\"growth.H0\": the reference member (growth.H0 = 0.05) is not a grid point");
  expect_error("[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.042]\n[grid.reference]\n\"growth.alpha1\" = 2\n",
               "'growth.alpha1' is not an axis of the grid");
  // zip: each axis holds its reference value, but not at the same position
  expect_error(
      "[grid]\ncombine = \"zip\"\n[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.042, 0.05]\n"
      "[[grid.axis]]\nkey = \"growth.alpha1\"\nvalues = [2.0, 1.829]\n",
      "(zip: the same position on every axis)");
}

TEST(GridAxes, ZipWithUnequalLengthsAndDuplicateAxesAreRefused) {
  expect_error(
      "[grid]\ncombine = \"zip\"\n[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.03, 0.042]\n"
      "[[grid.axis]]\nkey = \"growth.alpha1\"\nvalues = [1.829]\n",
      "s.toml:8: grid.axis[1] (growth.alpha1) has 1 values, grid.axis[0] (growth.H0) 2");
  expect_error(
      "[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.042]\n[[grid.axis]]\nkey = \"growth.H0\"\nvalues = [0.05]\n",
      "s.toml:6: grid.axis[1].key: 'growth.H0' is already the key of grid.axis[0] (line 3)");
  expect_error("[[grid.axis]]\nkey = \"a\"\nvalues = [1]\n[[grid.axis]]\nkey = \"perturbation.a\"\nvalues = [0.9]\n",
               "'a' is already the key of grid.axis[0]");
  expect_error("[grid]\na = [0.9, 1.1, 0.1]\n[[grid.axis]]\nkey = \"a\"\nvalues = [1]\n", "not both");
  expect_error("[grid]\ncombine = \"zip\"\na = [0.9, 1.1, 0.1]\n", "needs the axes as [[grid.axis]]");
  expect_error("[grid]\ncombine = \"sum\"\n[[grid.axis]]\nkey = \"a\"\nvalues = [1]\n", "grid.combine");
}

TEST(GridAxes, MechanicsAAndThePerturbationAGetDistinctNames) {
  const StudyConfig c = parse(
      "[[grid.axis]]\nkey = \"mechanics.a\"\nvalues = [0.02, 0.03]\n[[grid.axis]]\nkey = \"a\"\nvalues = [1.0]\n"
      "[grid.reference]\n\"mechanics.a\" = 0.02\n");
  EXPECT_EQ(c.grid.members()[1].name(), "mechanics.a=0.03_a=1");
}

TEST(GridAxes, AKeyThatChangesDtMovesTheSnapshotTimesOntoTheMembersOwnSteps) {
  StudyConfig c = parse_study_config(kMesh +
                                         "[snapshots]\nt = [0.01, 0.02]\n[[grid.axis]]\nkey = \"mechanics.K\"\n"
                                         "values = [5.0, 20.0]\n",
                                     "s.toml", ".");
  SimConfig sim = c.sim;
  sim.solver.a = 0.01;
  const double dt = sim.solver.time_step();  // K = 5
  const long long steps = std::llround(0.02 / dt);
  const std::vector<long long> snaps{0, std::llround(0.01 / dt), steps};
  const auto runs = plan_member_runs(c, c.grid.members(), sim, dt, steps, snaps);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].snapshot_steps, snaps);
  EXPECT_EQ(runs[0].dt, dt);
  EXPECT_DOUBLE_EQ(runs[1].sim.solver.law.K, 20.0);
  EXPECT_DOUBLE_EQ(runs[1].dt, dt / 2);  // dt ~ sqrt(rho / K)
  EXPECT_EQ(runs[1].steps, std::llround(0.02 / (dt / 2)));
  EXPECT_EQ(runs[1].snapshot_steps.size(), 3u);
}

}  // namespace
}  // namespace cf
