// Placeholder registration until the 'simulate' command lands; it says so and exits 2.
#include "host/cli/commands.hpp"
#include "host/core/error.hpp"

namespace cf::cli {
void register_simulate(CLI::App& app) {
  auto* sub = app.add_subcommand("simulate", "(not available in this build yet)");
  sub->allow_extras();
  sub->callback([] { throw UsageError("'cortexfold simulate' is not available in this build yet"); });
}
}  // namespace cf::cli
