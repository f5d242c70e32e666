// Placeholder registration until the 'study' command lands; it says so and exits 2.
#include "host/cli/commands.hpp"
#include "host/core/error.hpp"

namespace cf::cli {
void register_study(CLI::App& app) {
  auto* sub = app.add_subcommand("study", "(not available in this build yet)");
  sub->allow_extras();
  sub->callback([] { throw UsageError("'cortexfold study' is not available in this build yet"); });
}
}  // namespace cf::cli
