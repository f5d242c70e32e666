#pragma once
// The error hierarchy every command maps to an exit code (PMP habit: a small typed hierarchy).
//   UsageError    -> exit 2  (bad command line, bad option value, unknown config key)
//   DataError     -> exit 1  (malformed or invalid input file: names file and line/element)
//   IoError       -> exit 1  (cannot read/write a path, disk full)
//   NumericalError-> exit 1  (blow-up during a run: names step and node/element)
// Messages say what is wrong, where, and what to change.
#include <stdexcept>
#include <string>

namespace cf {

class Error : public std::runtime_error {
 public:
  Error(std::string msg, int exit_code) : std::runtime_error(std::move(msg)), exit_code_(exit_code) {}
  int exit_code() const noexcept { return exit_code_; }

 private:
  int exit_code_;
};

class UsageError : public Error {
 public:
  explicit UsageError(std::string msg) : Error(std::move(msg), 2) {}
};

/// Malformed/invalid input data. `kind` is a stable short class name used by the bad-input
/// corpus tests (e.g. "truncated", "index-range", "inverted-tet", "nan-coordinate").
class DataError : public Error {
 public:
  DataError(std::string kind, std::string msg) : Error(std::move(msg), 1), kind_(std::move(kind)) {}
  const std::string& kind() const noexcept { return kind_; }

 private:
  std::string kind_;
};

class IoError : public Error {
 public:
  explicit IoError(std::string msg) : Error(std::move(msg), 1) {}
};

class NumericalError : public Error {
 public:
  explicit NumericalError(std::string msg) : Error(std::move(msg), 1) {}
};

/// A run stopped by SIGINT/SIGTERM after writing its checkpoint; exit code 128 + signal
/// (130 for Ctrl-C, 143 for SIGTERM), as shells report a signal death.
class Interrupted : public Error {
 public:
  Interrupted(std::string msg, int sig) : Error(std::move(msg), 128 + sig) {}
};

/// "file:line: " prefix (line <= 0 omits it) for DataError messages.
std::string where(const std::string& file, long line = 0);

/// Throws DataError(kind, where(file,line) + msg). Helper so every reader phrases errors alike.
[[noreturn]] void throw_data_error(const std::string& kind, const std::string& file, long line, const std::string& msg);

}  // namespace cf
