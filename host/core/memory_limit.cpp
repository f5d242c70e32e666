#include "host/core/memory_limit.hpp"

#include <cmath>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <sstream>

#include "host/core/error.hpp"

namespace cf {

MemoryLimit parse_memory_limit(const std::string& text, const std::string& what) {
  MemoryLimit m;
  m.source = what;
  if (text == "off") return m;  // enforce = false
  const auto bad = [&] {
    throw UsageError(what + " '" + text + "': expected a size such as 512M, 8G, 1.5T or 4096 (bytes), or off");
  };
  if (text.empty()) bad();
  std::size_t pos = 0;
  double v = 0;
  try {
    v = std::stod(text, &pos);
  } catch (const std::exception&) {
    bad();
  }
  double mult = 1;
  std::string suffix = text.substr(pos);
  if (suffix.size() == 2 && (suffix[1] == 'B' || suffix[1] == 'b')) suffix.pop_back();  // "512MB" = "512M"
  if (suffix.empty())
    mult = 1;
  else if (suffix == "K" || suffix == "k")
    mult = 1024.0;
  else if (suffix == "M" || suffix == "m")
    mult = 1024.0 * 1024;
  else if (suffix == "G" || suffix == "g")
    mult = 1024.0 * 1024 * 1024;
  else if (suffix == "T" || suffix == "t")
    mult = 1024.0 * 1024 * 1024 * 1024;
  else
    bad();
  if (!(std::isfinite(v) && v > 0) || v * mult > 9.0e18) bad();
  m.bytes = static_cast<size64_t>(v * mult);
  m.enforce = true;
  return m;
}

size64_t read_mem_available(const std::string& meminfo_path) {
  std::ifstream is(meminfo_path);
  std::string line;
  while (std::getline(is, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream ls(line.substr(13));
    long long kb = -1;
    std::string unit;
    ls >> kb >> unit;
    if (!ls.fail() && kb >= 0 && unit == "kB") return static_cast<size64_t>(kb) * 1024;
    return 0;
  }
  return 0;
}

namespace {

// Free room of this process's cgroup (v2: memory.max - memory.current), 0 when unlimited or
// unknown. Containers and Slurm jobs limit memory this way while /proc/meminfo shows the host.
size64_t cgroup_room() {
  std::ifstream cg("/proc/self/cgroup");
  std::string line, rel;
  while (std::getline(cg, line))
    if (line.rfind("0::", 0) == 0) rel = line.substr(3);
  if (rel.empty()) return 0;
  const std::string dir = "/sys/fs/cgroup" + (rel == "/" ? std::string() : rel);
  std::ifstream mx(dir + "/memory.max"), cur(dir + "/memory.current");
  std::string max_s;
  long long used = -1;
  if (!(mx >> max_s) || max_s == "max" || !(cur >> used) || used < 0) return 0;
  long long lim = 0;
  try {
    lim = std::stoll(max_s);
  } catch (const std::exception&) {
    return 0;
  }
  return lim > used ? static_cast<size64_t>(lim - used) : 1;
}

}  // namespace

MemoryLimit resolve_memory_limit(const std::string& option) {
  if (!option.empty()) return parse_memory_limit(option, "--memory-limit");
  if (const char* env = std::getenv("CORTEXFOLD_MEMORY_LIMIT"); env && *env)
    return parse_memory_limit(env, "CORTEXFOLD_MEMORY_LIMIT");
  MemoryLimit m;
  const size64_t avail = read_mem_available();
  const size64_t room = cgroup_room();
  if (avail > 0) {
    m.bytes = avail;
    m.source = "MemAvailable in /proc/meminfo";
  }
  if (room > 0 && (m.bytes == 0 || room < m.bytes)) {
    m.bytes = room;
    m.source = "the cgroup's memory.max - memory.current";
  }
  m.enforce = m.bytes > 0;
  return m;
}

}  // namespace cf
