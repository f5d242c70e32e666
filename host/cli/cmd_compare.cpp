// Placeholder registration until the 'compare' command lands; it says so and exits 2.
#include "host/cli/commands.hpp"
#include "host/core/error.hpp"

namespace cf::cli {
void register_compare(CLI::App& app) {
  auto* sub = app.add_subcommand("compare", "(not available in this build yet)");
  sub->allow_extras();
  sub->callback([] { throw UsageError("'cortexfold compare' is not available in this build yet"); });
}
}  // namespace cf::cli
