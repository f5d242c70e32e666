#pragma once
// The logging setup of every command: where log lines go, how many, and in colour or not.
//
// Streams: results and requested output (tables, "wrote FILE") go to stdout; every log line
// ([info], [warning], [error], [debug]) and the progress line go to stderr, so
// `cortexfold info X > file` holds the description only.
// Level, strongest first: `-q/--quiet` (errors only) or `-v/--verbose` (debug) on the command
// line; else $CORTEXFOLD_LOG_LEVEL (error | warning | info | debug); else info.
// Colour: on when stderr is a terminal, off when it is not (a file, a pipe, a Slurm log) or
// when $NO_COLOR is set to anything non-empty (https://no-color.org).
#include <optional>
#include <string>
#include <string_view>

namespace cf::log {

enum class Level { Debug = 0, Info = 1, Warning = 2, Error = 3 };

/// "error" | "warning" | "info" | "debug" (also "warn"); std::nullopt for anything else.
std::optional<Level> parse_level(std::string_view name);
std::string_view level_name(Level l);

/// The level from the flags and the environment (see above). UsageError naming
/// CORTEXFOLD_LOG_LEVEL and the accepted names when the variable holds anything else.
Level resolve_level(bool quiet_flag, bool verbose_flag);

/// Installs the default spdlog logger (stderr, colour as above) at `level`. Call once, before
/// any command logs; every later spdlog:: call uses it.
void init(Level level);

/// The level init() installed (Info before init).
Level level();
/// Info lines and progress lines are shown (the level is info or debug). Commands hand
/// `!show_info()` to the parts that take a `quiet` flag.
bool show_info();
/// Debug output is shown (-v, or CORTEXFOLD_LOG_LEVEL=debug): e.g. gmsh's own log.
bool show_debug();
/// Whether terminal escape sequences (colour, \r-redrawn lines) may be written to stderr:
/// stderr is a terminal and $NO_COLOR is unset or empty.
bool stderr_is_color_terminal();
/// stderr is a terminal (progress redraws one line in place there).
bool stderr_is_tty();

/// Seconds between plain progress lines when stderr is not a terminal (`--progress-interval`).
inline constexpr double kDefaultProgressInterval = 30.0;
double progress_interval();
/// UsageError unless finite and > 0.
void set_progress_interval(double seconds);

}  // namespace cf::log
