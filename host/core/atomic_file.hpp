#pragma once
// Crash-safe output: write to "<path>.tmp-<pid>" in the same folder, fsync, then rename over
// <path>. An interrupted run leaves at most a *.tmp-* file, never a truncated <path> that
// reads as complete. Every writer in cortexfold (meshes, surfaces, HDF5, figures' inputs) goes
// through this.
#include <filesystem>
#include <functional>
#include <string>

namespace cf {

/// Temporary sibling path used by AtomicOutput for `final_path`.
std::filesystem::path temp_path_for(const std::filesystem::path& final_path);

/// Checks up front that `path`'s folder exists and is writable; throws IoError naming the
/// path and what to change otherwise. Commands call it before long computations.
void check_writable(const std::filesystem::path& path);

/// RAII: constructed with the final path; `tmp()` is where to write; `commit()` fsyncs and
/// renames into place (throws IoError on failure, e.g. disk full). If destroyed without
/// commit (exception, early return), the temporary file is removed.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::filesystem::path final_path);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  const std::filesystem::path& tmp() const { return tmp_; }
  const std::filesystem::path& final_path() const { return final_; }
  void commit();

 private:
  std::filesystem::path final_, tmp_;
  bool committed_ = false;
};

/// Convenience: writes a text/binary blob atomically. `writer` gets the temp path's ofstream
/// in binary mode; stream failures (e.g. `ulimit -f`, ENOSPC) raise IoError naming the path.
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& writer);

}  // namespace cf
