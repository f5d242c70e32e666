#include "host/core/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "host/core/error.hpp"

namespace cf {

namespace {

// What a non-regular file is, for the message.
const char* file_type_name(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void refuse_type(const std::string& path, std::string_view what, mode_t m) {
  throw IoError(path + ": the " + std::string(what) + " is " + file_type_name(m) +
                ", not a regular file; cortexfold reads its inputs only from regular files (for a pipe or a "
                "device, save the data to a file first and pass that file)");
}

[[noreturn]] void refuse_errno(const std::string& path, std::string_view what, int err) {
  if (err == ENOENT) throw IoError(path + ": no such file (the " + std::string(what) + "); check the path");
  throw IoError(path + ": cannot open the " + std::string(what) + " for reading (" + std::strerror(err) +
                "); check the path and its permissions");
}

}  // namespace

void check_input_file(const std::string& path, std::string_view what) {
  struct stat st {};
  // A path that cannot be stat'ed is left to the caller's open, whose message names it.
  if (::stat(path.c_str(), &st) != 0) return;
  if (!S_ISREG(st.st_mode)) refuse_type(path, what, st.st_mode);
}

std::string read_input_file(const std::string& path, std::string_view what, std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) refuse_errno(path, what, errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) refuse_errno(path, what, errno);
  if (!S_ISREG(st.st_mode)) refuse_type(path, what, st.st_mode);
  // A regular file never blocks; clearing O_NONBLOCK keeps read() semantics plain.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) (void)::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  std::string data(std::min(static_cast<std::size_t>(st.st_size), max_bytes), '\0');
  std::size_t got = 0;
  auto read_some = [&](char* dst, std::size_t n) -> std::size_t {
    for (;;) {
      const ssize_t r = ::read(fd, dst, n);
      if (r >= 0) return static_cast<std::size_t>(r);
      if (errno != EINTR) throw IoError(path + ": read failed (" + std::string(std::strerror(errno)) + ")");
    }
  };
  while (got < data.size()) {
    const std::size_t n = read_some(data.data() + got, data.size() - got);
    if (n == 0) break;  // the file shrank while it was read: keep what is there
    got += n;
  }
  data.resize(got);
  // The file may also have grown (or its size is not known, as for /proc files): read to the
  // real end, or to max_bytes.
  char buf[65536];
  while (data.size() < max_bytes) {
    const std::size_t n = read_some(buf, std::min(sizeof buf, max_bytes - data.size()));
    if (n == 0) break;
    data.append(buf, n);
  }
  return data;
}

}  // namespace cf
