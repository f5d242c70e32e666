#include "host/core/output_path.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "host/core/error.hpp"

namespace cf {
namespace fs = std::filesystem;

namespace {

std::string remedy_of(const CommandPath& p) { return p.remedy.empty() ? "choose another " + p.role : p.remedy; }

std::string named(const CommandPath& p) { return p.role + " " + p.path.string(); }

const char* kind_of(fs::file_type t) {
  switch (t) {
    case fs::file_type::directory:
      return "a folder";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::fifo:
      return "a FIFO (named pipe)";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

fs::path canonical_or_absolute(const fs::path& p) {
  // Absolute first: weakly_canonical leaves a relative path whose first element does not exist
  // relative ("r.h5" and "./../d/r.h5" would differ).
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec).lexically_normal();
  fs::path c = fs::weakly_canonical(abs, ec);
  return ec ? abs : c;
}

}  // namespace

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ea, eb;
  const bool xa = fs::exists(a, ea), xb = fs::exists(b, eb);
  if (xa && xb) {
    std::error_code ec;
    const bool eq = fs::equivalent(a, b, ec);
    if (!ec) return eq;
  }
  return canonical_or_absolute(a) == canonical_or_absolute(b);
}

void check_output_paths(const std::vector<CommandPath>& outputs, const std::vector<CommandPath>& inputs) {
  for (size_t i = 0; i < outputs.size(); ++i) {
    const CommandPath& o = outputs[i];
    if (o.path.empty()) throw UsageError(o.role + ": the path is empty; " + remedy_of(o));
    std::error_code ec;
    const fs::file_status st = fs::status(o.path, ec);
    if (!ec && fs::exists(st) && st.type() != fs::file_type::regular)
      throw UsageError(named(o) + " is " + kind_of(st.type()) + ", not a file cortexfold may replace; " + remedy_of(o));
    for (const CommandPath& in : inputs)
      if (!in.path.empty() && same_file(o.path, in.path))
        throw UsageError(named(o) + " is the input " + named(in) + ": writing it would destroy the input; " +
                         remedy_of(o));
    for (size_t j = 0; j < i; ++j)
      if (same_file(o.path, outputs[j].path))
        throw UsageError(named(o) + " is also " + named(outputs[j]) + ": one file cannot hold both; " + remedy_of(o));
    fs::path dir = o.path.parent_path();
    if (dir.empty()) dir = ".";
    if (!fs::is_directory(dir, ec)) {
      if (fs::exists(dir, ec))
        throw IoError(named(o) + ": '" + dir.string() + "' is a file, not a folder; " + remedy_of(o));
      throw IoError(named(o) + ": the folder '" + dir.string() + "' does not exist; create it or " + remedy_of(o));
    }
    if (::access(dir.c_str(), W_OK) != 0)
      throw IoError(named(o) + ": the folder '" + dir.string() + "' is not writable (" + std::strerror(errno) + "); " +
                    remedy_of(o));
  }
}

void check_output_folder(const CommandPath& o, const std::vector<CommandPath>& inputs) {
  if (o.path.empty()) throw UsageError(o.role + ": the path is empty; " + remedy_of(o));
  for (const CommandPath& in : inputs)
    if (!in.path.empty() && same_file(o.path, in.path))
      throw UsageError(named(o) + " is the input " + named(in) + ": a folder cannot replace it; " + remedy_of(o));
  std::error_code ec;
  const fs::file_status st = fs::status(o.path, ec);
  if (!ec && st.type() == fs::file_type::regular) throw IoError(named(o) + " is a file, not a folder; " + remedy_of(o));
  if (!ec && fs::exists(st) && st.type() != fs::file_type::directory)
    throw UsageError(named(o) + " is " + kind_of(st.type()) + ", not a folder; " + remedy_of(o));
  // The folder itself when it exists, else the nearest existing ancestor (where the run creates it).
  fs::path dir = canonical_or_absolute(o.path);
  while (!fs::exists(dir, ec) && dir.has_parent_path() && dir.parent_path() != dir) dir = dir.parent_path();
  if (!fs::is_directory(dir, ec))
    throw IoError(named(o) + ": '" + dir.string() +
                  "' is not a folder, so the output folder cannot be created there; " + remedy_of(o));
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw IoError(named(o) + ": the folder '" + dir.string() + "' is not writable (" + std::strerror(errno) + "); " +
                  remedy_of(o));
}

int remove_stale_temporaries_in(const fs::path& dir, const std::string& stem) {
  int removed = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    const auto at = n.rfind(".tmp-");
    if (at == std::string::npos) continue;
    if (!stem.empty() && n.substr(0, at) != stem) continue;
    const std::string pid = n.substr(at + 5);
    if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    const long p = std::stol(pid);
    if (p <= 0 || p == static_cast<long>(::getpid())) continue;
    std::error_code rec;
    if (::kill(static_cast<pid_t>(p), 0) != 0 && errno == ESRCH && e.is_regular_file(rec) && fs::remove(e.path(), rec))
      ++removed;
  }
  return removed;
}

}  // namespace cf
