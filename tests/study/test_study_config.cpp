// Study configuration: the embedded default, the paper's config, and rejections.
#include <gtest/gtest.h>

#include "host/core/error.hpp"
#include "host/study/grid.hpp"
#include "host/study/study.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

TEST(StudyConfig, EmbeddedDefaultIsA3x3GridOnAGradedEllipsoid) {
  StudyConfig c = load_study_config("");
  EXPECT_EQ(c.grid.size(), 9);
  EXPECT_EQ(c.grid.a.values, (std::vector<double>{0.9, 1.0, 1.1}));
  EXPECT_EQ(c.grid.reference_index(), 4);
  ASSERT_TRUE(c.generate.has_value());
  EXPECT_EQ(c.generate->algorithm3d, 1);  // Delaunay: deterministic
  EXPECT_DOUBLE_EQ(c.generate->h, 0.028);
  EXPECT_EQ(c.snapshot_t, (std::vector<double>{0.0112, 0.2012, 0.4919}));
  EXPECT_EQ(c.textures.size(), 2u);
  EXPECT_FALSE(c.wavelength);  // [analysis] wavelength: off unless asked for
  EXPECT_TRUE(
      parse_study_config("[mesh.generate]\nsize = 0.1\n[analysis]\nwavelength = true\n", "s.toml", ".").wavelength);
}

TEST(StudyConfig, PaperConfigHasThe121MembersAndSeedTimeStep) {
  const auto src = std::string(kSourceDir) + "/studies/paper.toml";
  StudyConfig c = load_study_config(src);
  EXPECT_EQ(c.grid.size(), 121);
  EXPECT_DOUBLE_EQ(c.grid.a.values.front(), 0.9);
  EXPECT_DOUBLE_EQ(c.grid.a.values.back(), 1.1);
  EXPECT_DOUBLE_EQ(c.grid.a.values[5], 1.0);  // rounded grid values: the reference is exact
  EXPECT_EQ(c.snapshot_steps, (std::vector<long long>{500, 9000, 22000}));
  EXPECT_DOUBLE_EQ(c.sim.solver.a, 0.01);
  EXPECT_DOUBLE_EQ(c.sim.solver.time_step(), 0.05 * 0.01 * std::sqrt(0.01 / 5.0));
}

TEST(StudyConfig, MemberMatrixAndNames) {
  StudyGrid g;
  g.a = AxisRange::from_range(0.9, 1.1, 0.1);
  g.b = AxisRange{{1.0, 1.05}};
  auto m = g.members();
  ASSERT_EQ(m.size(), 6u);
  EXPECT_EQ(m[3].name(), "a1.0000_b1.0500");
  EXPECT_EQ(m[3].index, 3);
  EXPECT_NEAR(m[5].M().determinant(), 1.0, 1e-15);  // c = 1/(ab): volume preserved
  EXPECT_EQ(g.reference_index(), 2);
}

TEST(StudyConfig, RejectsBadValuesNamingTheKey) {
  auto expect_usage = [](const std::string& text, const std::string& fragment) {
    try {
      parse_study_config(text, "s.toml", ".");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_usage("[mesh.generate]\nsize = 0.1\n[grid]\na = [1.1, 0.9, 0.1]\n", "grid.a");
  expect_usage("[mesh.generate]\nsize = 0.1\n[snapshots]\nsteps = [-5]\n", "snapshots.steps");
  expect_usage("[mesh.generate]\nsize = 0.1\n[analysis]\ntextures = [\"A7\"]\n", "A7");
  expect_usage("[mesh.generate]\nsize = 0.1\n[analysis]\nmass = \"heavy\"\n", "analysis.mass");
  expect_usage("[mesh.generate]\nsize = 0.1\n[analysis]\nwavelength = \"yes\"\n", "analysis.wavelength");
  expect_usage("[mesh]\npath = \"x.mesh\"\n[mesh.generate]\nsize = 0.1\n", "not both");
  expect_usage("[grid]\na = [1, 1, 0]\n", "[mesh]");
  expect_usage("[mesh.generate]\nsize = 0.1\n[mechanics]\nmu_grey = 2\n", "mu_grey");
}

TEST(StudyConfig, RefusesRequestsThatWouldNeverFinishOrNeverWork) {
  auto expect_usage = [](const std::string& text, const std::string& fragment) {
    try {
      parse_study_config(text, "s.toml", ".");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const std::string mesh = "[mesh.generate]\nsize = 0.1\n";
  expect_usage(mesh + "[analysis]\nsmooth_steps = 1000000000\n", "s.toml:4: analysis.smooth_steps: must be <= 10000");
  expect_usage(mesh + "[analysis]\neigenpairs = 1000000\n", "s.toml:4: analysis.eigenpairs: must be <= 500");
  expect_usage("[study]\nout = \"\"\n" + mesh, "s.toml:2: study.out: must not be empty");
  expect_usage(mesh + "[grid]\na_values = [1e-300, 1.0]\n", "s.toml:4: grid.a_values: 1e-300 is outside [0.5, 2]");
  expect_usage(mesh + "[grid]\nb = [0.9, 3.1, 0.1]\n", "s.toml:4: grid.b: 2.1 is outside [0.5, 2]");
  // a and b within bounds, but 1/(ab) is not.
  expect_usage(mesh + "[grid]\na_values = [1.0, 1.9]\nb_values = [1.0, 1.9]\n", "1/(ab) = 0.277");
}

TEST(StudyConfig, AcceptsTheBoundsThemselves) {
  const StudyConfig c = parse_study_config(
      "[mesh.generate]\nsize = 0.1\n[grid]\na_values = [0.5, 1.0]\nb_values = [1.0, 2.0]\n[analysis]\n"
      "smooth_steps = 10000\neigenpairs = 500\n",
      "s.toml", ".");
  EXPECT_EQ(c.grid.size(), 4);
  EXPECT_EQ(c.compare.smooth_steps, 10000);
  EXPECT_EQ(c.compare.eigen.num_pairs, 500);
  EXPECT_NE(c.eigenpairs_where.find("s.toml:8: analysis.eigenpairs"), std::string::npos) << c.eigenpairs_where;
}

}  // namespace
}  // namespace cf
