#pragma once
// One registration function per subcommand, each in its own host/cli/cmd_<name>.cpp.
// A command's callback does its work and throws cf::Error subclasses on failure; main()
// maps UsageError -> exit 2, every other cf::Error -> exit 1, CLI11 parse errors -> exit 2.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <string>
#include <thread>

#include "host/core/error.hpp"

namespace cf::cli {

void register_info(CLI::App& app);
void register_mesh(CLI::App& app);
void register_simulate(CLI::App& app);
void register_analyze(CLI::App& app);
void register_compare(CLI::App& app);
void register_study(CLI::App& app);
void register_plot(CLI::App& app);
void register_export(CLI::App& app);

/// The most threads (or one-thread processes) an option such as `mesh --threads` accepts:
/// 4 x std::thread::hardware_concurrency(), at least 256. Parallel phases scale at most to the
/// hardware threads, so more only oversubscribes the cores, while every thread reserves a stack
/// and counts against the user's process limit (ulimit -u): 10000 can fail in thread creation
/// or exhaust memory. The factor 4 leaves room for deliberate oversubscription; the floor 256
/// lets a command line written for a large node (128 cores x 2-way SMT) run on a small machine.
inline long long max_threads_option() {
  return std::max(256LL, 4LL * static_cast<long long>(std::thread::hardware_concurrency()));
}
/// UsageError (exit 2) naming `option` when n is outside [0, max_threads_option()].
inline void check_threads_option(long long n, const std::string& option, const char* zero_means) {
  const long long hi = max_threads_option();
  if (n < 0 || n > hi)
    throw UsageError(fmt::format("{} {}: must be 0 ({}) or 1..{} (4 x the {} hardware threads here, at least 256)",
                                 option, n, zero_means, hi, std::thread::hardware_concurrency()));
}

}  // namespace cf::cli
