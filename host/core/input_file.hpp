#pragma once
// The one gate every input file passes before it is read (meshes, surfaces, configs, results):
// only regular files are read. A FIFO would block the open or the read forever, a character
// device (/dev/zero, /dev/urandom) has no size and never ends, a directory or a socket holds no
// data. Messages name the path, what it is, and what to do.
#include <cstddef>
#include <string>
#include <string_view>

namespace cf {

/// Throws IoError when `path` exists but is not a regular file (symbolic links are followed); a
/// path that does not exist or cannot be stat'ed passes, for the caller's open to report.
/// `what` is the role of the file in the message ("mesh", "config file", ...). Used where a
/// library opens the file itself (HDF5, toml++); read_input_file does the same check on the
/// open descriptor.
void check_input_file(const std::string& path, std::string_view what = "input file");

/// The whole content of a regular file. Opened with O_NONBLOCK so that a FIFO put in place after
/// any earlier check still cannot block, then checked with fstat on the open descriptor (no
/// check-then-open race), then read to its end, or to `max_bytes` (format detection reads only
/// the first bytes). Throws IoError naming the path: cannot open, not a regular file, or a read
/// error.
std::string read_input_file(const std::string& path, std::string_view what = "input file",
                            std::size_t max_bytes = static_cast<std::size_t>(-1));

}  // namespace cf
