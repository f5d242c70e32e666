// libFuzzer target for the TOML configuration readers: each input is taken as the text of
//   1. a model configuration (`cortexfold simulate --config`: apply_toml_text, host/sim), and
//   2. a study configuration (`cortexfold study CONFIG`: parse_study_config, host/study; its
//      model sections go through the same apply_toml_table).
// cf::Error (UsageError naming file, line and key) is the documented refusal of bad input;
// anything else (crash, sanitizer report, another exception escaping) is a finding.
// parse_study_config only resolves a relative mesh.path against base_dir (no file is opened),
// so the fuzzer touches no files.
#include <cstddef>
#include <cstdint>
#include <string>

#include "host/core/error.hpp"
#include "host/sim/sim_config.hpp"
#include "host/study/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    cf::SimConfig cfg;
    cf::apply_toml_text(text, "fuzz.toml", cfg);
    (void)cf::sim_config_to_toml(cfg);  // the resolved config is written back into every output
    (void)cf::sim_config_to_json(cfg);
  } catch (const cf::Error&) {
    // documented refusal of bad input
  }
  try {
    (void)cf::parse_study_config(text, "fuzz-study.toml", "/nonexistent-fuzz-base");
  } catch (const cf::Error&) {
    // documented refusal of bad input
  }
  return 0;
}
