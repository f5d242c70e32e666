#include "host/study/member_files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "host/core/error.hpp"
#include "host/core/signals.hpp"

namespace cf {
namespace fs = std::filesystem;

fs::path member_result_path(const fs::path& out_dir, const Member& m) {
  return out_dir / "members" / (m.name() + ".h5");
}

fs::path member_analysis_path(const fs::path& out_dir, const Member& m) {
  return out_dir / "members" / (m.name() + ".analysis.h5");
}

void make_output_dirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw IoError(dir.string() + ": cannot create the output folder (" + ec.message() + "); choose another --out");
}

void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    const auto at = n.rfind(".tmp-");
    if (at == std::string::npos) continue;
    const std::string pid = n.substr(at + 5);
    if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    const long p = std::stol(pid);
    if (::kill(static_cast<pid_t>(p), 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
  }
}

MemberLock::MemberLock(const fs::path& path, const std::string& label, bool quiet) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(path.string() + ": cannot create the member lock file (" + std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  if (!quiet) spdlog::info("{}: another process is running this member; waiting for it", label);
  while (::flock(fd_, LOCK_EX) != 0) {
    if (errno != EINTR) throw IoError(path.string() + ": cannot lock (" + std::strerror(errno) + ")");
    if (stop_requested()) throw Interrupted(label + ": stopped while waiting for the member lock", stop_requested());
  }
}

MemberLock::~MemberLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace cf
