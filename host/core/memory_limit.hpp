#pragma once
// How much memory this process may use: the one reading of --memory-limit and
// CORTEXFOLD_MEMORY_LIMIT, used by the run's up-front check (host/sim/run.hpp) and by the readers
// that bound decoded data (host/io/io_detail.hpp).
#include <string>

#include "kernels/types.hpp"

namespace cf {

/// The memory a run may use. bytes <= 0 with enforce = false: no check ("off", or unknown).
struct MemoryLimit {
  size64_t bytes = 0;
  bool enforce = false;
  std::string source;  ///< where it came from, for messages ("MemAvailable in /proc/meminfo")
};
/// "off" (no check), or a size: a number of bytes with an optional binary suffix K, M, G, T
/// (KiB ... TiB; "1.5G", "512M", "4096"). UsageError naming `what` otherwise.
MemoryLimit parse_memory_limit(const std::string& text, const std::string& what);
/// `option` when not empty, else $CORTEXFOLD_MEMORY_LIMIT when set, else the available
/// memory: MemAvailable of /proc/meminfo, lowered to the free room of this process's cgroup
/// (cgroup v2 memory.max - memory.current) when that is smaller. Unknown: not enforced.
MemoryLimit resolve_memory_limit(const std::string& option);
/// MemAvailable of a meminfo-format file in bytes; 0 when the file or the line is missing.
size64_t read_mem_available(const std::string& meminfo_path = "/proc/meminfo");

}  // namespace cf
