// The material-law keys of the run configuration (mechanics.law, mechanics.mr_beta): parsed,
// validated, reaching the solver, recorded in the resolved config only for a non-default law.
#include <gtest/gtest.h>

#include "host/core/error.hpp"
#include "host/sim/sim_config.hpp"

namespace cf {
namespace {

TEST(SimConfigLaw, MooneyRivlinIsSelectedAndRoundTrips) {
  SimConfig c;
  apply_toml_text("[mechanics]\nlaw = \"mooney-rivlin\"\nmr_beta = 0.4\n", "run.toml", c);
  EXPECT_EQ(c.solver.law.kind, MaterialLaw::MooneyRivlin);
  EXPECT_DOUBLE_EQ(c.solver.law.mr_beta, 0.4);
  const std::string t = sim_config_to_toml(c);
  EXPECT_NE(t.find("law = \"mooney-rivlin\""), std::string::npos) << t;
  EXPECT_NE(sim_config_to_json(c).find("\"mr_beta\": 0.4"), std::string::npos);
  SimConfig d;
  apply_toml_text(t, "roundtrip", d);
  EXPECT_EQ(d.solver.law.kind, MaterialLaw::MooneyRivlin);
  EXPECT_EQ(sim_config_to_json(d), sim_config_to_json(c));
  apply_config_assignment("mechanics.law=neo-hookean", d);
  EXPECT_EQ(d.solver.law.kind, MaterialLaw::NeoHookean);
}

TEST(SimConfigLaw, DefaultLawKeysAreNotRecorded) {
  const SimConfig c;
  EXPECT_EQ(c.solver.law.kind, MaterialLaw::NeoHookean);
  EXPECT_EQ(sim_config_to_toml(c).find("law ="), std::string::npos);
  EXPECT_EQ(sim_config_to_json(c).find("mr_beta"), std::string::npos);
}

TEST(SimConfigLaw, BadLawAndBetaAreRefusedNamingTheKey) {
  SimConfig c;
  try {
    apply_toml_text("[mechanics]\nlaw = \"ogden\"\n", "run.toml", c);
    FAIL();
  } catch (const UsageError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("run.toml:2"), std::string::npos) << m;
    EXPECT_NE(m.find("one of neo-hookean, mooney-rivlin"), std::string::npos) << m;
  }
  EXPECT_THROW(apply_toml_text("[mechanics]\nlaw = \"mooney-rivlin\"\nmr_beta = -0.1\n", "run.toml", c), UsageError);
  EXPECT_THROW(apply_config_assignment("mechanics.mr_beta=2", c), UsageError);
  EXPECT_THROW(apply_config_assignment("mechanics.law=gent", c), UsageError);
}

}  // namespace
}  // namespace cf
