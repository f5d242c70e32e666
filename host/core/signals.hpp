#pragma once
// SIGINT/SIGTERM handling for long runs: the first signal sets a flag that run loops poll
// (they then write a final checkpoint and exit cleanly with code 130/143); a second one
// restores the default action and re-raises, so an impatient Ctrl-C still stops the process.
namespace cf {

/// Installs the handlers (idempotent).
void install_stop_handlers();
/// The signal number received, or 0.
int stop_requested();

}  // namespace cf
