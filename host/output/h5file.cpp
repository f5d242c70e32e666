#include "host/output/h5file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <type_traits>
#include <utility>

#include "host/core/error.hpp"
#include "host/core/input_file.hpp"

namespace cf::h5 {
namespace fs = std::filesystem;

namespace {

// Arrays whose payload exceeds this many bytes are chunked + shuffle + deflate(4).
constexpr std::size_t kChunkThresholdBytes = 64 * 1024;
// Target payload of one chunk: well below HDF5's default 1 MiB per-dataset chunk cache, so a
// chunk being written or read stays cached.
constexpr std::size_t kChunkTargetBytes = 256 * 1024;
constexpr unsigned kDeflateLevel = 4;

// HDF5 prints its error stack to stderr by default; cortexfold reports through exceptions, so
// printing is switched off once (before any other HDF5 call of this layer).
//
// H5dont_atexit: HDF5 1.10 cannot release a file whose H5Fclose failed (e.g. the final flush
// hit ENOSPC or the file-size limit): the id stays registered and closing it again, which
// HDF5's own atexit clean-up does, segfaults. Without the atexit hook a process that reports
// the IoError exits with its exit code instead of crashing. Every File closes its file in its
// destructor, so nothing relies on the hook.
void quiet_hdf5() {
  static const bool done = [] {
    H5dont_atexit();  // only effective before the library initialises; harmless otherwise
    H5open();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

// H5dont_atexit() must come before anything initialises HDF5, and a static initialiser in any
// translation unit may (the H5T_NATIVE_* macros call H5open): a constructor of priority 101
// runs before every C++ dynamic initialiser. (Under ASan the initialisation order changed and
// the at-exit crash above came back.)
__attribute__((constructor(101))) void cf_hdf5_dont_atexit() { H5dont_atexit(); }

// The most specific message of HDF5's current error stack (captured right after a failing
// call, before the next API call clears it). For system-call failures HDF5's description
// contains "error message = '<strerror>'"; that part is returned alone.
herr_t innermost_error_cb(unsigned n, const H5E_error2_t* err, void* data) {
  if (n == 0 && err && err->desc) *static_cast<std::string*>(data) = err->desc;
  return 0;
}

std::string hdf5_error_detail() {
  std::string desc;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_error_cb, &desc);
  const std::string key = "error message = '";
  auto p = desc.find(key);
  if (p != std::string::npos) {
    auto q = desc.find('\'', p + key.size());
    if (q != std::string::npos) return desc.substr(p + key.size(), q - p - key.size());
  }
  return desc.empty() ? std::string("no detail from HDF5") : desc;
}

// RAII for one HDF5 identifier with its close function.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer c) : id_(id), close_(c) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      close();
      id_ = std::exchange(o.id_, -1);
      close_ = o.close_;
    }
    return *this;
  }
  ~Hid() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now and returns HDF5's status (data of chunked datasets and metadata can be
  /// written at close time, so writers check it).
  herr_t close() {
    herr_t rc = 0;
    if (id_ >= 0) rc = close_(std::exchange(id_, -1));
    return rc;
  }

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

void require_absolute(const std::string& p) {
  if (p.empty() || p[0] != '/') {
    throw std::invalid_argument("cf::h5: object path '" + p + "' must be absolute (start with '/')");
  }
}

std::vector<std::string> split_path(const std::string& p) {
  std::vector<std::string> parts;
  std::size_t i = 0;
  while (i < p.size()) {
    while (i < p.size() && p[i] == '/') ++i;
    std::size_t j = i;
    while (j < p.size() && p[j] != '/') ++j;
    if (j > i) parts.push_back(p.substr(i, j - i));
    i = j;
  }
  return parts;
}

std::string dims_str(const std::vector<hsize_t>& d) {
  if (d.empty()) return "scalar";
  std::string s = "[";
  for (std::size_t i = 0; i < d.size(); ++i) s += (i ? " x " : "") + std::to_string(d[i]);
  return s + "]";
}

std::size_t element_count(const std::vector<hsize_t>& dims) {
  std::size_t n = 1;
  for (hsize_t d : dims) {
    if (d != 0 && n > std::numeric_limits<std::size_t>::max() / d) {
      throw std::invalid_argument("cf::h5: dataset shape " + dims_str(dims) + " overflows size_t");
    }
    n *= static_cast<std::size_t>(d);
  }
  return n;
}

Hid make_lcpl() {
  Hid lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8);
  return lcpl;
}

Hid make_space(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return Hid(H5Screate(H5S_SCALAR), H5Sclose);
  return Hid(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
}

Hid make_vlen_utf8_type() {
  Hid t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

std::vector<hsize_t> space_dims(hid_t space) {
  int nd = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> d(static_cast<std::size_t>(std::max(nd, 0)));
  if (nd > 0) H5Sget_simple_extent_dims(space, d.data(), nullptr);
  return d;
}

// Chunk shape for a chunked dataset: inner dimensions kept whole as far as the target allows,
// the outer ones cut, so a chunk holds <= kChunkTargetBytes (at least one element per axis).
std::vector<hsize_t> chunk_dims(const std::vector<hsize_t>& dims, std::size_t elem_size) {
  std::vector<hsize_t> c(dims.size(), 1);
  hsize_t budget = std::max<hsize_t>(1, kChunkTargetBytes / elem_size);
  for (std::size_t k = dims.size(); k-- > 0;) {
    c[k] = std::max<hsize_t>(1, std::min<hsize_t>(dims[k], budget));
    budget = std::max<hsize_t>(1, budget / c[k]);
  }
  return c;
}

const char* class_name(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER:
      return "integer";
    case H5T_FLOAT:
      return "float";
    case H5T_STRING:
      return "string";
    case H5T_COMPOUND:
      return "compound";
    case H5T_ENUM:
      return "enum";
    case H5T_ARRAY:
      return "array";
    default:
      return "other";
  }
}

// Describes what a stored type is, e.g. "int64", "float32", "string".
std::string type_desc(hid_t type) {
  H5T_class_t c = H5Tget_class(type);
  std::size_t sz = H5Tget_size(type);
  if (c == H5T_INTEGER) {
    return std::string(H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(8 * sz);
  }
  if (c == H5T_FLOAT) return "float" + std::to_string(8 * sz);
  return class_name(c);
}

// Whether a stored numeric type converts to the requested memory type without loss.
bool converts_losslessly(hid_t stored, hid_t mem) {
  H5T_class_t cs = H5Tget_class(stored), cm = H5Tget_class(mem);
  std::size_t ss = H5Tget_size(stored), sm = H5Tget_size(mem);
  if (cs == H5T_FLOAT) return cm == H5T_FLOAT && ss <= sm;
  if (cs != H5T_INTEGER) return false;
  if (cm == H5T_FLOAT) return ss <= 4;  // ints up to 32 bits are exact in a double
  if (cm != H5T_INTEGER) return false;
  bool s_signed = H5Tget_sign(stored) != H5T_SGN_NONE, m_signed = H5Tget_sign(mem) != H5T_SGN_NONE;
  if (s_signed) return m_signed && ss <= sm;
  return m_signed ? ss < sm : ss <= sm;
}

template <class T>
struct NumTraits;
template <>
struct NumTraits<double> {
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
};
template <>
struct NumTraits<std::int32_t> {
  static hid_t mem() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
};
template <>
struct NumTraits<std::int64_t> {
  static hid_t mem() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
};
template <>
struct NumTraits<std::uint8_t> {
  static hid_t mem() { return H5T_NATIVE_UINT8; }
  static hid_t file() { return H5T_STD_U8LE; }
};

}  // namespace

// ------------------------------------------------------------------------------ internals
namespace {

// Error helpers: every message names the file (its final path, and the temporary one being
// written), the operation and the object.
struct FileAccess {
  [[noreturn]] static void io_fail(const File& f, const fs::path& tmp, const std::string& op) {
    std::string detail = hdf5_error_detail();
    std::string where = f.path().string();
    if (!tmp.empty()) where += " (being written as " + tmp.string() + ")";
    throw IoError(where + ": " + op + " failed (" + detail +
                  "); nothing was written at the final path: check free disk space, the file-size "
                  "limit (ulimit -f) and permissions, then rerun");
  }
  [[noreturn]] static void data_fail(const File& f, const std::string& kind, const std::string& msg) {
    throw DataError(kind, f.path().string() + ": " + msg);
  }
};

Hid open_object(const File& f, const std::string& p) {
  require_absolute(p);
  if (!f.exists(p)) {
    FileAccess::data_fail(f, "h5-missing",
                          "object " + p +
                              " is missing (was the file written by another cortexfold "
                              "version or by a run that did not reach that stage?)");
  }
  Hid o(H5Oopen(f.id(), p.c_str(), H5P_DEFAULT), H5Oclose);
  if (!o.valid()) FileAccess::data_fail(f, "h5-corrupt", "cannot open " + p + " (" + hdf5_error_detail() + ")");
  return o;
}

Hid open_dataset(const File& f, const std::string& p) {
  require_absolute(p);
  if (!f.exists(p)) {
    FileAccess::data_fail(f, "h5-missing",
                          "dataset " + p +
                              " is missing (was the file written by another cortexfold "
                              "version or by a run that did not reach that stage?)");
  }
  Hid d(H5Dopen2(f.id(), p.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) FileAccess::data_fail(f, "h5-type", p + " is not a dataset");
  return d;
}

template <class T>
std::vector<T> read_numeric(const File& f, const std::string& p, std::vector<hsize_t>* dims_out) {
  Hid d = open_dataset(f, p);
  Hid type(H5Dget_type(d.get()), H5Tclose);
  if (!converts_losslessly(type.get(), NumTraits<T>::mem())) {
    Hid want(H5Tcopy(NumTraits<T>::file()), H5Tclose);
    FileAccess::data_fail(f, "h5-type",
                          "dataset " + p + " holds " + type_desc(type.get()) + ", expected " + type_desc(want.get()) +
                              " (or a narrower type of the same kind)");
  }
  Hid space(H5Dget_space(d.get()), H5Sclose);
  std::vector<hsize_t> dims = space_dims(space.get());
  // The shape is whatever the file declares (a chunked dataset of 10^12 rows takes a few bytes):
  // refuse one larger than this machine's memory before allocating, and name the dataset and
  // its size if the allocation fails anyway.
  double bytes = static_cast<double>(sizeof(T));
  for (hsize_t n : dims) bytes *= static_cast<double>(n);
  const auto gib = [](double b) { return fmt::format("{:.4g} GiB", b / (1024.0 * 1024.0 * 1024.0)); };
  const auto named = [&] {
    return "dataset " + p + " of shape " + dims_str(dims) + " (" + std::to_string(sizeof(T)) + "-byte values, " +
           gib(bytes) + ")";
  };
  const double phys = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  if (phys > 0 && bytes > phys)
    FileAccess::data_fail(f, "memory",
                          named() + " is larger than this machine's memory (" + gib(phys) +
                              "): the file is damaged or not a cortexfold file");
  std::vector<T> out;
  try {
    out.resize(element_count(dims));
  } catch (const std::bad_alloc&) {
    FileAccess::data_fail(f, "memory", "out of memory reading " + named() + "; free memory or use a machine with more");
  }
  if (!out.empty() && H5Dread(d.get(), NumTraits<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    FileAccess::data_fail(f, "h5-corrupt", "reading dataset " + p + " failed (" + hdf5_error_detail() + ")");
  }
  if (dims_out) *dims_out = dims;
  return out;
}

// Reads a scalar string stored as variable- or fixed-length (h5py writes either).
std::string read_string_from(const File& f, hid_t obj, bool is_attr, const std::string& what) {
  Hid type(is_attr ? H5Aget_type(obj) : H5Dget_type(obj), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING) {
    FileAccess::data_fail(f, "h5-type", what + " holds " + type_desc(type.get()) + ", expected a string");
  }
  Hid space(is_attr ? H5Aget_space(obj) : H5Dget_space(obj), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) {
    FileAccess::data_fail(f, "h5-type", what + " is not a scalar string");
  }
  auto rd = [&](hid_t mem, void* buf) {
    herr_t rc = is_attr ? H5Aread(obj, mem, buf) : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
    if (rc < 0) FileAccess::data_fail(f, "h5-corrupt", "reading " + what + " failed (" + hdf5_error_detail() + ")");
  };
  if (H5Tis_variable_str(type.get()) > 0) {
    Hid mem = make_vlen_utf8_type();
    char* buf = nullptr;
    rd(mem.get(), &buf);
    std::string s = buf ? buf : "";
    if (buf) H5free_memory(buf);
    return s;
  }
  std::size_t n = H5Tget_size(type.get());
  Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.get(), n);
  H5Tset_strpad(mem.get(), H5T_STR_NULLPAD);
  std::string s(n, '\0');
  rd(mem.get(), s.data());
  auto z = s.find('\0');
  if (z != std::string::npos) s.resize(z);
  return s;
}

}  // namespace

// ------------------------------------------------------------------------------ lifetime

File File::create(const fs::path& path) {
  quiet_hdf5();
  File f;
  f.final_ = path;
  f.atomic_ = std::make_unique<AtomicOutput>(path);  // throws IoError when the folder is unusable
  f.tmp_ = f.atomic_->tmp();
  Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // Earliest file format (HDF5's default): readable by every HDF5 1.8+ reader, including the
  // ones bundled with ParaView/VisIt.
  f.fid_ = H5Fcreate(f.tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (f.fid_ < 0) FileAccess::io_fail(f, f.tmp_, "creating the HDF5 file");
  f.writable_ = true;
  return f;
}

File File::open_read(const fs::path& path) {
  quiet_hdf5();
  File f;
  f.final_ = path;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw IoError(path.string() +
                  ": no such file (check the path; results are written by "
                  "`cortexfold simulate` / `analyze` / `study`)");
  }
  if (fs::is_directory(path, ec)) throw IoError(path.string() + ": is a folder, expected an HDF5 file");
  check_input_file(path.string(), "HDF5 file");
  htri_t is = H5Fis_hdf5(path.c_str());
  if (is < 0) throw IoError(path.string() + ": cannot read (" + hdf5_error_detail() + ")");
  if (is == 0) {
    throw DataError("not-hdf5", path.string() +
                                    ": not an HDF5 file (or its superblock is damaged); "
                                    "expected a cortexfold .h5 result");
  }
  f.fid_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f.fid_ < 0) {
    throw DataError("h5-corrupt", path.string() + ": cannot open as HDF5 (" + hdf5_error_detail() +
                                      "); the file is damaged or truncated: rerun");
  }
  bool complete = false;
  if (H5Aexists(f.fid_, "complete") > 0) {
    Hid a(H5Aopen(f.fid_, "complete", H5P_DEFAULT), H5Aclose);
    std::int64_t v = 0;
    if (a.valid() && H5Aread(a.get(), H5T_NATIVE_INT64, &v) >= 0) complete = (v == 1);
  }
  if (!complete) {
    throw IoError(path.string() + ": incomplete (the run that wrote it was interrupted); rerun or --resume");
  }
  return f;
}

File File::open_update(const fs::path& path) {
  { File check = open_read(path); }  // refuses missing, non-HDF5 and incomplete files
  File f;
  f.final_ = path;
  f.atomic_ = std::make_unique<AtomicOutput>(path);
  f.tmp_ = f.atomic_->tmp();
  std::error_code ec;
  fs::copy_file(path, f.tmp_, fs::copy_options::overwrite_existing, ec);
  if (ec) {
    throw IoError(path.string() + ": cannot copy to " + f.tmp_.string() + " for updating (" + ec.message() +
                  "); check free disk space in that folder");
  }
  f.fid_ = H5Fopen(f.tmp_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f.fid_ < 0) FileAccess::io_fail(f, f.tmp_, "opening the copy read-write");
  f.writable_ = true;
  return f;
}

File::File(File&& o) noexcept
    : fid_(std::exchange(o.fid_, -1)),
      final_(std::move(o.final_)),
      tmp_(std::move(o.tmp_)),
      writable_(o.writable_),
      committed_(o.committed_),
      atomic_(std::move(o.atomic_)) {}

File& File::operator=(File&& o) noexcept {
  if (this != &o) {
    if (fid_ >= 0) H5Fclose(fid_);
    atomic_.reset();
    fid_ = std::exchange(o.fid_, -1);
    final_ = std::move(o.final_);
    tmp_ = std::move(o.tmp_);
    writable_ = o.writable_;
    committed_ = o.committed_;
    atomic_ = std::move(o.atomic_);
  }
  return *this;
}

File::~File() {
  // Without commit(): close (status ignored: a destructor cannot report, and the file is
  // discarded anyway; a failed close is never retried, see quiet_hdf5), then AtomicOutput's
  // destructor removes the temporary file.
  if (fid_ >= 0) H5Fclose(fid_);
  fid_ = -1;
}

void File::flush() {
  if (fid_ < 0) throw std::logic_error("cf::h5::File::flush on a closed file");
  if (!writable_) return;
  if (H5Fflush(fid_, H5F_SCOPE_GLOBAL) < 0) FileAccess::io_fail(*this, tmp_, "flushing");
}

void File::commit() {
  if (fid_ < 0 || !writable_ || committed_) {
    throw std::logic_error("cf::h5::File::commit on a closed or read-only file: " + final_.string());
  }
  set_attr("/", "complete", std::int64_t{1});
  if (H5Fflush(fid_, H5F_SCOPE_GLOBAL) < 0) FileAccess::io_fail(*this, tmp_, "flushing before close");
  herr_t rc = H5Fclose(fid_);
  fid_ = -1;
  if (rc < 0) FileAccess::io_fail(*this, tmp_, "closing");
  atomic_->commit();  // fsync + rename; IoError on failure (the temporary is then removed)
  committed_ = true;
}

// ------------------------------------------------------------------------------ structure

bool File::exists(const std::string& obj_path) const {
  require_absolute(obj_path);
  std::string prefix;
  for (const std::string& part : split_path(obj_path)) {
    prefix += "/" + part;
    if (H5Lexists(fid_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (H5Oexists_by_name(fid_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;  // dangling link
  }
  return true;
}

void File::create_group(const std::string& group_path) {
  require_absolute(group_path);
  if (exists(group_path)) {
    Hid o(H5Oopen(fid_, group_path.c_str(), H5P_DEFAULT), H5Oclose);
    if (H5Iget_type(o.get()) != H5I_GROUP) {
      throw std::logic_error("cf::h5: " + group_path + " exists in " + final_.string() + " and is not a group");
    }
    return;
  }
  Hid lcpl = make_lcpl();
  Hid g(H5Gcreate2(fid_, group_path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) FileAccess::io_fail(*this, tmp_, "creating group " + group_path);
  if (g.close() < 0) FileAccess::io_fail(*this, tmp_, "closing group " + group_path);
}

namespace {
herr_t collect_name_cb(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> File::list(const std::string& group_path) const {
  Hid g = open_object(*this, group_path);
  if (H5Iget_type(g.get()) != H5I_GROUP) FileAccess::data_fail(*this, "h5-type", group_path + " is not a group");
  std::vector<std::string> names;
  hsize_t idx = 0;
  if (H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect_name_cb, &names) < 0) {
    FileAccess::data_fail(*this, "h5-corrupt", "listing " + group_path + " failed (" + hdf5_error_detail() + ")");
  }
  std::sort(names.begin(), names.end());
  return names;
}

// ------------------------------------------------------------------------------ datasets

namespace {

// Creates (or reuses, when shape and type match; else replaces) dataset `p` and writes `buf`.
// Reports every failure, including the close, through FileAccess::io_fail.
void write_dataset(File& f, const fs::path& tmp, const std::string& p, hid_t file_type, hid_t mem_type, const void* buf,
                   std::size_t n_elems, const std::vector<hsize_t>& dims) {
  require_absolute(p);
  if (n_elems != element_count(dims)) {
    throw std::invalid_argument("cf::h5: dataset " + p + ": " + std::to_string(n_elems) + " values given for shape " +
                                dims_str(dims));
  }
  Hid d;
  if (f.exists(p)) {
    Hid o(H5Oopen(f.id(), p.c_str(), H5P_DEFAULT), H5Oclose);
    if (H5Iget_type(o.get()) != H5I_DATASET) {
      throw std::logic_error("cf::h5: " + p + " exists in " + f.path().string() + " and is not a dataset");
    }
    o.close();
    Hid old(H5Dopen2(f.id(), p.c_str(), H5P_DEFAULT), H5Dclose);
    Hid old_type(H5Dget_type(old.get()), H5Tclose);
    Hid old_space(H5Dget_space(old.get()), H5Sclose);
    bool same = H5Tequal(old_type.get(), file_type) > 0 && space_dims(old_space.get()) == dims &&
                (H5Sget_simple_extent_type(old_space.get()) == H5S_SCALAR) == dims.empty();
    if (same) {
      d = std::move(old);
    } else {
      // Different shape or type: unlink and recreate (the old storage is not reclaimed
      // inside the file; h5repack compacts it).
      old.close();
      if (H5Ldelete(f.id(), p.c_str(), H5P_DEFAULT) < 0) FileAccess::io_fail(f, tmp, "replacing dataset " + p);
    }
  }
  if (!d.valid()) {
    Hid space = make_space(dims);
    Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    std::size_t elem = H5Tget_size(file_type);
    if (!dims.empty() && n_elems * elem > kChunkThresholdBytes && H5Tis_variable_str(file_type) <= 0) {
      std::vector<hsize_t> c = chunk_dims(dims, elem);
      H5Pset_chunk(dcpl.get(), static_cast<int>(c.size()), c.data());
      H5Pset_shuffle(dcpl.get());
      if (H5Pset_deflate(dcpl.get(), kDeflateLevel) < 0) FileAccess::io_fail(f, tmp, "enabling deflate for " + p);
    }
    Hid lcpl = make_lcpl();
    d = Hid(H5Dcreate2(f.id(), p.c_str(), file_type, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT), H5Dclose);
    if (!d.valid()) FileAccess::io_fail(f, tmp, "creating dataset " + p + " " + dims_str(dims));
  }
  if (n_elems > 0 && H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
    FileAccess::io_fail(f, tmp, "writing dataset " + p + " " + dims_str(dims));
  }
  // Chunked data sits in the chunk cache until the dataset is closed: check the close too.
  if (d.close() < 0) FileAccess::io_fail(f, tmp, "writing dataset " + p + " " + dims_str(dims) + " (at close)");
}

template <class T>
void write_numeric(File& f, const fs::path& tmp, const std::string& p, const std::vector<T>& data,
                   const std::vector<hsize_t>& dims) {
  write_dataset(f, tmp, p, NumTraits<T>::file(), NumTraits<T>::mem(), data.data(), data.size(), dims);
}

}  // namespace

void File::write(const std::string& path, const std::vector<double>& data, const std::vector<hsize_t>& dims) {
  write_numeric(*this, tmp_, path, data, dims);
}
void File::write(const std::string& path, const std::vector<std::int32_t>& data, const std::vector<hsize_t>& dims) {
  write_numeric(*this, tmp_, path, data, dims);
}
void File::write(const std::string& path, const std::vector<std::int64_t>& data, const std::vector<hsize_t>& dims) {
  write_numeric(*this, tmp_, path, data, dims);
}
void File::write(const std::string& path, const std::vector<std::uint8_t>& data, const std::vector<hsize_t>& dims) {
  write_numeric(*this, tmp_, path, data, dims);
}

void File::write_string(const std::string& path, const std::string& value) {
  Hid t = make_vlen_utf8_type();
  const char* p = value.c_str();  // stored up to the first NUL (C string semantics of HDF5)
  write_dataset(*this, tmp_, path, t.get(), t.get(), &p, 1, {});
}

std::vector<double> File::read_double(const std::string& path, std::vector<hsize_t>* dims) const {
  return read_numeric<double>(*this, path, dims);
}
std::vector<std::int32_t> File::read_int32(const std::string& path, std::vector<hsize_t>* dims) const {
  return read_numeric<std::int32_t>(*this, path, dims);
}
std::vector<std::int64_t> File::read_int64(const std::string& path, std::vector<hsize_t>* dims) const {
  return read_numeric<std::int64_t>(*this, path, dims);
}
std::vector<std::uint8_t> File::read_uint8(const std::string& path, std::vector<hsize_t>* dims) const {
  return read_numeric<std::uint8_t>(*this, path, dims);
}

std::string File::read_string(const std::string& path) const {
  Hid d = open_dataset(*this, path);
  return read_string_from(*this, d.get(), false, "dataset " + path);
}

std::vector<hsize_t> File::dims(const std::string& path) const {
  Hid d = open_dataset(*this, path);
  Hid space(H5Dget_space(d.get()), H5Sclose);
  return space_dims(space.get());
}

// ------------------------------------------------------------------------------ attributes

namespace {

void write_attr(File& f, const fs::path& tmp, const std::string& obj_path, const std::string& name, hid_t file_type,
                hid_t mem_type, const void* buf) {
  Hid o = open_object(f, obj_path);
  if (H5Aexists(o.get(), name.c_str()) > 0 && H5Adelete(o.get(), name.c_str()) < 0) {
    FileAccess::io_fail(f, tmp, "replacing attribute " + name + " of " + obj_path);
  }
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid acpl(H5Pcreate(H5P_ATTRIBUTE_CREATE), H5Pclose);
  H5Pset_char_encoding(acpl.get(), H5T_CSET_UTF8);
  Hid a(H5Acreate2(o.get(), name.c_str(), file_type, space.get(), acpl.get(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) FileAccess::io_fail(f, tmp, "creating attribute " + name + " of " + obj_path);
  if (H5Awrite(a.get(), mem_type, buf) < 0)
    FileAccess::io_fail(f, tmp, "writing attribute " + name + " of " + obj_path);
  if (a.close() < 0) FileAccess::io_fail(f, tmp, "writing attribute " + name + " of " + obj_path + " (at close)");
}

Hid open_attr(const File& f, const std::string& obj_path, const std::string& name, Hid& obj) {
  obj = open_object(f, obj_path);
  if (H5Aexists(obj.get(), name.c_str()) <= 0) {
    FileAccess::data_fail(f, "h5-missing", "attribute '" + name + "' of " + obj_path + " is missing");
  }
  Hid a(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) FileAccess::data_fail(f, "h5-corrupt", "cannot open attribute '" + name + "' of " + obj_path);
  return a;
}

template <class T>
T read_numeric_attr(const File& f, const std::string& obj_path, const std::string& name) {
  Hid obj;
  Hid a = open_attr(f, obj_path, name, obj);
  Hid type(H5Aget_type(a.get()), H5Tclose);
  Hid space(H5Aget_space(a.get()), H5Sclose);
  std::string what = "attribute '" + name + "' of " + obj_path;
  if (!converts_losslessly(type.get(), NumTraits<T>::mem())) {
    FileAccess::data_fail(f, "h5-type",
                          what + " holds " + type_desc(type.get()) + ", expected " +
                              (std::is_same_v<T, double> ? "a float" : "an integer"));
  }
  if (H5Sget_simple_extent_npoints(space.get()) != 1) FileAccess::data_fail(f, "h5-type", what + " is not a scalar");
  T v{};
  if (H5Aread(a.get(), NumTraits<T>::mem(), &v) < 0) {
    FileAccess::data_fail(f, "h5-corrupt", "reading " + what + " failed (" + hdf5_error_detail() + ")");
  }
  return v;
}

}  // namespace

void File::set_attr(const std::string& obj_path, const std::string& name, double v) {
  write_attr(*this, tmp_, obj_path, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v);
}
void File::set_attr(const std::string& obj_path, const std::string& name, std::int64_t v) {
  write_attr(*this, tmp_, obj_path, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v);
}
void File::set_attr(const std::string& obj_path, const std::string& name, const std::string& v) {
  Hid t = make_vlen_utf8_type();
  const char* p = v.c_str();
  write_attr(*this, tmp_, obj_path, name, t.get(), t.get(), &p);
}

double File::attr_double(const std::string& obj_path, const std::string& name) const {
  return read_numeric_attr<double>(*this, obj_path, name);
}
std::int64_t File::attr_int(const std::string& obj_path, const std::string& name) const {
  return read_numeric_attr<std::int64_t>(*this, obj_path, name);
}
std::string File::attr_string(const std::string& obj_path, const std::string& name) const {
  Hid obj;
  Hid a = open_attr(*this, obj_path, name, obj);
  return read_string_from(*this, a.get(), true, "attribute '" + name + "' of " + obj_path);
}

bool File::has_attr(const std::string& obj_path, const std::string& name) const {
  if (!exists(obj_path)) return false;
  Hid o(H5Oopen(fid_, obj_path.c_str(), H5P_DEFAULT), H5Oclose);
  return o.valid() && H5Aexists(o.get(), name.c_str()) > 0;
}

}  // namespace cf::h5
