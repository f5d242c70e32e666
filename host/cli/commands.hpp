#pragma once
// One registration function per subcommand, each in its own host/cli/cmd_<name>.cpp.
// A command's callback does its work and throws cf::Error subclasses on failure; main()
// maps UsageError -> exit 2, every other cf::Error -> exit 1, CLI11 parse errors -> exit 2.
#include <CLI/CLI.hpp>

namespace cf::cli {

void register_info(CLI::App& app);
void register_mesh(CLI::App& app);
void register_simulate(CLI::App& app);
void register_analyze(CLI::App& app);
void register_compare(CLI::App& app);
void register_study(CLI::App& app);
void register_plot(CLI::App& app);
void register_export(CLI::App& app);

}  // namespace cf::cli
