#include "host/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "host/core/error.hpp"

namespace cf {
namespace fs = std::filesystem;

fs::path temp_path_for(const fs::path& final_path) {
  fs::path p = final_path;
  p += ".tmp-" + std::to_string(::getpid());
  return p;
}

void check_writable(const fs::path& path) {
  fs::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    if (fs::exists(dir, ec))
      throw IoError(path.string() + ": '" + dir.string() + "' is a file, not a folder; choose another output path");
    throw IoError(path.string() + ": output folder '" + dir.string() +
                  "' does not exist; create it or choose another --out");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw IoError(path.string() + ": output folder '" + dir.string() + "' is not writable (" + std::strerror(errno) +
                  "); choose another --out");
  }
}

AtomicOutput::AtomicOutput(fs::path final_path) : final_(std::move(final_path)), tmp_(temp_path_for(final_)) {
  check_writable(final_);
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
}

void AtomicOutput::commit() {
  int fd = ::open(tmp_.c_str(), O_RDONLY);
  if (fd < 0) {
    throw IoError(final_.string() + ": temporary file " + tmp_.string() + " vanished (" + std::strerror(errno) + ")");
  }
  if (::fsync(fd) != 0) {
    int e = errno;
    ::close(fd);
    throw IoError(final_.string() + ": cannot flush to disk (" + std::strerror(e) + ")");
  }
  ::close(fd);
  std::error_code ec;
  fs::rename(tmp_, final_, ec);
  if (ec) throw IoError(final_.string() + ": cannot move the finished file into place (" + ec.message() + ")");
  committed_ = true;
}

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& writer) {
  AtomicOutput out(path);
  {
    std::ofstream os(out.tmp(), std::ios::binary | std::ios::trunc);
    if (!os) throw IoError(path.string() + ": cannot open for writing (" + std::strerror(errno) + ")");
    writer(os);
    os.flush();
    if (!os) {
      throw IoError(path.string() +
                    ": write failed (disk full or file-size limit?); nothing was "
                    "written in its place");
    }
  }
  out.commit();
}

}  // namespace cf
