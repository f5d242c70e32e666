// Run configuration: TOML and --set assignments, unknown keys rejected by name, round trip.
#include <gtest/gtest.h>

#include "host/core/error.hpp"
#include "host/sim/sim_config.hpp"

namespace cf {
namespace {

TEST(SimConfig, TomlSetsParametersIncludingTallinenSchedule) {
  SimConfig c;
  apply_toml_text(
      "[growth]\nalpha1 = 1.85\nH0 = 0.084\nH1 = -0.042\nmode = \"tangential\"\n[solver]\nscatter = \"element\"\n"
      "block_size = 512\n[core]\nenabled = false\n",
      "run.toml", c);
  EXPECT_DOUBLE_EQ(c.solver.growth.alpha(1.0), 1.85);
  EXPECT_DOUBLE_EQ(c.solver.growth.H(1.0), 0.042);
  EXPECT_EQ(c.solver.scatter, ScatterVariant::ElementColoured);
  EXPECT_EQ(c.solver.block_size, 512);
  EXPECT_FALSE(c.core.enabled);
}

TEST(SimConfig, UnknownKeyIsRejectedNamingKeyAndLine) {
  SimConfig c;
  try {
    apply_toml_text("[growth]\nalpha1 = 1.85\nH_zero = 0.1\n", "run.toml", c);
    FAIL();
  } catch (const UsageError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("run.toml:3"), std::string::npos) << m;
    EXPECT_NE(m.find("growth.H_zero"), std::string::npos) << m;
  }
  EXPECT_THROW(apply_toml_text("[mech]\nK = 5\n", "run.toml", c), UsageError);
  EXPECT_THROW(apply_toml_text("[mechanics]\nK = \"five\"\n", "run.toml", c), UsageError);
  EXPECT_THROW(apply_toml_text("[mechanics]\nK = -1\n", "run.toml", c), UsageError);
  EXPECT_THROW(apply_config_assignment("growth.alpha2=1", c), UsageError);
  EXPECT_THROW(apply_config_assignment("growth.alpha1=abc", c), UsageError);
}

TEST(SimConfig, SetAssignmentAndTomlRoundTrip) {
  SimConfig c;
  apply_config_assignment("mechanics.dt_factor=0.1", c);
  apply_config_assignment("contact.midplane=true", c);
  apply_config_assignment("solver.scatter=atomic", c);
  EXPECT_DOUBLE_EQ(c.solver.dt_factor, 0.1);
  EXPECT_TRUE(c.solver.contact.midplane);
  const std::string t = sim_config_to_toml(c);
  SimConfig d;
  apply_toml_text(t, "roundtrip", d);
  EXPECT_EQ(sim_config_to_toml(d), t);
  EXPECT_EQ(sim_config_to_json(d), sim_config_to_json(c));
  EXPECT_EQ(sim_config_keys().size(), 47u);  // the keys listed in sim_config.hpp
}

}  // namespace
}  // namespace cf
