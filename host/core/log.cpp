#include "host/core/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "host/core/error.hpp"

namespace cf::log {
namespace {
Level g_level = Level::Info;
double g_progress_interval = kDefaultProgressInterval;

spdlog::level::level_enum to_spdlog(Level l) {
  switch (l) {
    case Level::Debug:
      return spdlog::level::debug;
    case Level::Info:
      return spdlog::level::info;
    case Level::Warning:
      return spdlog::level::warn;
    case Level::Error:
      return spdlog::level::err;
  }
  return spdlog::level::info;
}
}  // namespace

std::optional<Level> parse_level(std::string_view name) {
  if (name == "error") return Level::Error;
  if (name == "warning" || name == "warn") return Level::Warning;
  if (name == "info") return Level::Info;
  if (name == "debug") return Level::Debug;
  return std::nullopt;
}

std::string_view level_name(Level l) {
  switch (l) {
    case Level::Debug:
      return "debug";
    case Level::Info:
      return "info";
    case Level::Warning:
      return "warning";
    case Level::Error:
      return "error";
  }
  return "info";
}

Level resolve_level(bool quiet_flag, bool verbose_flag) {
  if (quiet_flag && verbose_flag) throw UsageError("-q/--quiet and -v/--verbose exclude each other");
  if (quiet_flag) return Level::Error;
  if (verbose_flag) return Level::Debug;
  const char* env = std::getenv("CORTEXFOLD_LOG_LEVEL");
  if (env == nullptr || *env == 0) return Level::Info;
  if (auto l = parse_level(env)) return *l;
  throw UsageError(std::string("CORTEXFOLD_LOG_LEVEL=") + env +
                   ": not a log level; use error, warning, info or debug (or unset it for info)");
}

bool stderr_is_tty() { return ::isatty(STDERR_FILENO) == 1; }

bool stderr_is_color_terminal() {
  const char* no_color = std::getenv("NO_COLOR");
  return stderr_is_tty() && (no_color == nullptr || *no_color == 0);
}

void init(Level level) {
  g_level = level;
  const auto mode = stderr_is_color_terminal() ? spdlog::color_mode::always : spdlog::color_mode::never;
  auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>(mode);
  auto logger = std::make_shared<spdlog::logger>("", std::move(sink));
  logger->set_level(to_spdlog(level));
  // Warnings and errors are written at once: a killed run still shows why.
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(std::move(logger));
}

Level level() { return g_level; }
double progress_interval() { return g_progress_interval; }
void set_progress_interval(double seconds) {
  if (!(std::isfinite(seconds) && seconds > 0))
    throw UsageError("--progress-interval " + std::to_string(seconds) +
                     ": the interval must be a number of seconds > 0");
  g_progress_interval = seconds;
}
bool show_info() { return g_level <= Level::Info; }
bool show_debug() { return g_level <= Level::Debug; }

}  // namespace cf::log
