#pragma once
// Thin RAII layer over the HDF5 C API (the C++ API of Debian's libhdf5 is not thread-safe and
// adds nothing here). All cortexfold HDF5 files (docs/hdf5-schema.md) go through it.
//
// Crash safety: File::create writes to a temporary sibling (see host/core/atomic_file.hpp);
// commit() sets the root attribute `complete = 1`, closes, and renames into place. A reader
// opening with open_read() refuses a file whose `complete` attribute is missing or 0, naming
// the file, so a half-written result is never taken as whole.
//
// Arrays are row-major; `dims` gives the shape, e.g. {n, 3} for positions. Dataset paths are
// absolute ("/mesh/nodes"); intermediate groups are created as needed.
//
// Thread-safety: none. Debian's libhdf5 is built without --enable-threadsafe, so every HDF5
// call (through any File) must be made from one thread at a time; cortexfold makes them from
// the main thread only, outside OpenMP regions.
//
// Storage (docs/hdf5-schema.md): arrays larger than 64 KiB are chunked with shuffle + deflate
// (level 4), smaller ones contiguous; strings are scalar variable-length UTF-8. HDF5's
// automatic error-stack printing is turned off; failures become IoError (writes, including
// ENOSPC / `ulimit -f`, detected from H5Dwrite/H5Dclose/H5Fflush/H5Fclose return codes) or
// DataError (missing or mistyped objects when reading), naming the file, the operation and the
// object.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "host/core/atomic_file.hpp"

namespace cf::h5 {

class File {
 public:
  /// New file written atomically (temp + rename on commit()). Throws IoError if the folder is
  /// not writable.
  static File create(const std::filesystem::path& path);
  /// Existing complete file, read-only. Throws IoError/DataError (naming the file) when it is
  /// missing, not HDF5, or incomplete.
  static File open_read(const std::filesystem::path& path);
  /// Existing file opened read-write in place (used for checkpoint files, which are themselves
  /// written via create()+commit() each time, and for `cortexfold analyze` adding groups: that
  /// copies to a temp, edits, and renames on commit()).
  static File open_update(const std::filesystem::path& path);
  // open_update always works on a copy: the complete file is copied to
  // cf::temp_path_for(path) and opened read-write there; the original is untouched until
  // commit() renames the copy over it, and destruction without commit() discards the copy.
  // Refuses incomplete files like open_read.
  //
  // After an IoError from a full disk / file-size limit, HDF5 1.10 cannot release the failed
  // file (a closed-failed id stays registered until exit); the library's atexit clean-up is
  // disabled so the process still exits with the IoError's code. Exit after such an error.

  File(File&&) noexcept;
  File& operator=(File&&) noexcept;
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File();  ///< without commit(): closes and removes the temporary file

  bool exists(const std::string& obj_path) const;
  void create_group(const std::string& group_path);
  std::vector<std::string> list(const std::string& group_path) const;  ///< child names, sorted

  // Datasets (created, or overwritten when they exist with the same shape and type).
  void write(const std::string& path, const std::vector<double>& data, const std::vector<hsize_t>& dims);
  void write(const std::string& path, const std::vector<std::int32_t>& data, const std::vector<hsize_t>& dims);
  void write(const std::string& path, const std::vector<std::int64_t>& data, const std::vector<hsize_t>& dims);
  void write(const std::string& path, const std::vector<std::uint8_t>& data, const std::vector<hsize_t>& dims);
  void write_string(const std::string& path, const std::string& value);  ///< scalar variable-length UTF-8

  std::vector<double> read_double(const std::string& path, std::vector<hsize_t>* dims = nullptr) const;
  std::vector<std::int32_t> read_int32(const std::string& path, std::vector<hsize_t>* dims = nullptr) const;
  std::vector<std::int64_t> read_int64(const std::string& path, std::vector<hsize_t>* dims = nullptr) const;
  std::vector<std::uint8_t> read_uint8(const std::string& path, std::vector<hsize_t>* dims = nullptr) const;
  std::string read_string(const std::string& path) const;
  /// Shape of an existing dataset without reading it ({} for a scalar). DataError naming the
  /// file when `path` is missing or not a dataset.
  std::vector<hsize_t> dims(const std::string& path) const;

  // Attributes on a group or dataset (created or replaced).
  void set_attr(const std::string& obj_path, const std::string& name, double v);
  void set_attr(const std::string& obj_path, const std::string& name, std::int64_t v);
  void set_attr(const std::string& obj_path, const std::string& name, const std::string& v);
  /// A plain int (ambiguous between the double and int64 overloads) is stored as int64. A C
  /// string is stored as a string.
  void set_attr(const std::string& obj_path, const std::string& name, int v) {
    set_attr(obj_path, name, static_cast<std::int64_t>(v));
  }
  void set_attr(const std::string& obj_path, const std::string& name, const char* v) {
    set_attr(obj_path, name, std::string(v));
  }
  double attr_double(const std::string& obj_path, const std::string& name) const;
  std::int64_t attr_int(const std::string& obj_path, const std::string& name) const;
  std::string attr_string(const std::string& obj_path, const std::string& name) const;
  bool has_attr(const std::string& obj_path, const std::string& name) const;

  /// Flush to disk without finishing (snapshots written during a run).
  void flush();
  /// Marks complete, closes, renames into place. After commit() the object is closed.
  void commit();

  const std::filesystem::path& path() const { return final_; }
  hid_t id() const { return fid_; }

 private:
  File() = default;
  hid_t fid_ = -1;
  std::filesystem::path final_, tmp_;
  bool writable_ = false, committed_ = false;
  // Owns the temporary sibling (removed on destruction without commit(); fsync + rename on
  // commit()). Null for read-only files.
  std::unique_ptr<AtomicOutput> atomic_;
};

}  // namespace cf::h5
