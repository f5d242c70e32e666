// cf::h5::File: dataset/attribute round trips, storage layout, atomic commit, refusal of
// incomplete files, and write failures (missing folder, file-size limit in a child process).
#include "host/output/h5file.hpp"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "host/core/error.hpp"
#include "testutil.hpp"

namespace fs = std::filesystem;
using cf::h5::File;

namespace {

template <class T>
bool bit_equal(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Layout and filter list of a dataset, read with the raw C API (independent of File's code).
struct Layout {
  H5D_layout_t layout;
  std::vector<H5Z_filter_t> filters;
  unsigned deflate_level = 0;
  std::vector<hsize_t> chunk;
};
Layout layout_of(const File& f, const std::string& p) {
  Layout L{};
  hid_t d = H5Dopen2(f.id(), p.c_str(), H5P_DEFAULT);
  hid_t pl = H5Dget_create_plist(d);
  L.layout = H5Pget_layout(pl);
  int nf = H5Pget_nfilters(pl);
  for (int i = 0; i < nf; ++i) {
    unsigned flags = 0, cd[8] = {0};
    std::size_t ncd = 8;
    char name[64];
    unsigned cfg = 0;
    H5Z_filter_t id = H5Pget_filter2(pl, static_cast<unsigned>(i), &flags, &ncd, cd, sizeof name, name, &cfg);
    L.filters.push_back(id);
    if (id == H5Z_FILTER_DEFLATE && ncd > 0) L.deflate_level = cd[0];
  }
  if (L.layout == H5D_CHUNKED) {
    L.chunk.resize(8);
    int nd = H5Pget_chunk(pl, 8, L.chunk.data());
    L.chunk.resize(static_cast<std::size_t>(nd));
  }
  H5Pclose(pl);
  H5Dclose(d);
  return L;
}

}  // namespace

TEST(H5File, RoundTripsEveryNumericTypeBitExactly) {
  auto dir = cf::test::scratch_dir("h5_roundtrip");
  const fs::path p = dir / "types.h5";
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> dbl = {0.0,
                                   -0.0,
                                   1.0 / 3.0,
                                   -inf,
                                   inf,
                                   std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::denorm_min(),
                                   std::numeric_limits<double>::max()};
  const std::vector<std::int32_t> i32 = {std::numeric_limits<std::int32_t>::min(), -1, 0, 1,
                                         std::numeric_limits<std::int32_t>::max(), 7};
  const std::vector<std::int64_t> i64 = {std::numeric_limits<std::int64_t>::min(), 0,
                                         std::numeric_limits<std::int64_t>::max(), 1LL << 53};
  const std::vector<std::uint8_t> u8 = {0, 1, 127, 128, 255, 42};
  std::vector<double> big(100000);  // 800 kB: chunked + compressed path
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> U(-1, 1);
  for (double& v : big) v = U(rng);
  std::vector<std::int32_t> big_i(30000);
  for (std::size_t i = 0; i < big_i.size(); ++i) big_i[i] = static_cast<std::int32_t>(i * 2654435761u);
  {
    File f = File::create(p);
    f.write("/a/dbl", dbl, {4, 2});
    f.write("/a/i32", i32, {2, 3});
    f.write("/a/i64", i64, {4});
    f.write("/a/u8", u8, {1, 2, 3});
    f.write("/b/big", big, {25000, 4});
    f.write("/b/big_i", big_i, {10000, 3});
    f.write("/c/scalar", std::vector<double>{2.5}, {});
    f.write("/c/empty", std::vector<double>{}, {0, 3});
    f.commit();
  }
  File r = File::open_read(p);
  std::vector<hsize_t> d;
  EXPECT_TRUE(bit_equal(r.read_double("/a/dbl", &d), dbl));
  EXPECT_EQ(d, (std::vector<hsize_t>{4, 2}));
  EXPECT_TRUE(bit_equal(r.read_int32("/a/i32", &d), i32));
  EXPECT_EQ(d, (std::vector<hsize_t>{2, 3}));
  EXPECT_TRUE(bit_equal(r.read_int64("/a/i64", &d), i64));
  EXPECT_EQ(d, (std::vector<hsize_t>{4}));
  EXPECT_TRUE(bit_equal(r.read_uint8("/a/u8", &d), u8));
  EXPECT_EQ(d, (std::vector<hsize_t>{1, 2, 3}));
  EXPECT_TRUE(bit_equal(r.read_double("/b/big", &d), big));
  EXPECT_EQ(d, (std::vector<hsize_t>{25000, 4}));
  EXPECT_TRUE(bit_equal(r.read_int32("/b/big_i"), big_i));
  EXPECT_EQ(r.read_double("/c/scalar", &d), std::vector<double>{2.5});
  EXPECT_TRUE(d.empty());
  EXPECT_TRUE(r.read_double("/c/empty", &d).empty());
  EXPECT_EQ(d, (std::vector<hsize_t>{0, 3}));
  EXPECT_EQ(r.dims("/b/big"), (std::vector<hsize_t>{25000, 4}));
  // Narrower stored integers widen losslessly; the reverse is refused.
  EXPECT_TRUE(bit_equal(r.read_int64("/a/i32"), std::vector<std::int64_t>(i32.begin(), i32.end())));
  EXPECT_THROW(r.read_int32("/a/i64"), cf::DataError);
  EXPECT_THROW(r.read_double("/a/i64"), cf::DataError);
  EXPECT_THROW(r.read_int32("/a/dbl"), cf::DataError);
}

TEST(H5File, ChunksAndCompressesOnlyArraysAbove64KiB) {
  auto dir = cf::test::scratch_dir("h5_layout");
  const fs::path p = dir / "layout.h5";
  {
    File f = File::create(p);
    f.write("/at_limit", std::vector<double>(8192, 1.0), {8192});      // exactly 64 KiB
    f.write("/above", std::vector<double>(8193 * 3, 1.0), {8193, 3});  // > 64 KiB
    f.write("/big3d", std::vector<std::uint8_t>(300 * 300 * 3, 7), {300, 300, 3});
    f.commit();
  }
  File r = File::open_read(p);
  Layout small = layout_of(r, "/at_limit");
  EXPECT_EQ(small.layout, H5D_CONTIGUOUS);
  EXPECT_TRUE(small.filters.empty());
  for (const char* name : {"/above", "/big3d"}) {
    Layout L = layout_of(r, name);
    EXPECT_EQ(L.layout, H5D_CHUNKED) << name;
    ASSERT_EQ(L.filters.size(), 2u) << name;
    EXPECT_EQ(L.filters[0], H5Z_FILTER_SHUFFLE) << name;  // shuffle runs before deflate
    EXPECT_EQ(L.filters[1], H5Z_FILTER_DEFLATE) << name;
    EXPECT_EQ(L.deflate_level, 4u) << name;
  }
  Layout a = layout_of(r, "/above");
  EXPECT_EQ(a.chunk, (std::vector<hsize_t>{8193, 3}));  // 196 kB fits in one 256 KiB chunk
  Layout b = layout_of(r, "/big3d");
  ASSERT_EQ(b.chunk.size(), 3u);
  EXPECT_EQ(b.chunk[2], 3u);
  EXPECT_EQ(b.chunk[1], 300u);
  EXPECT_LE(b.chunk[0] * b.chunk[1] * b.chunk[2], 256u * 1024u);
  std::vector<std::uint8_t> back = r.read_uint8("/big3d");
  EXPECT_EQ(back, std::vector<std::uint8_t>(300 * 300 * 3, 7));
}

TEST(H5File, StringsAreScalarVariableLengthUtf8) {
  auto dir = cf::test::scratch_dir("h5_strings");
  const fs::path p = dir / "s.h5";
  const std::string utf8 = "\xC2\xB5_g = 1 \xE2\x89\xA5 0, r\xC3\xA9sum\xC3\xA9\n[growth]\nalpha = 4.0\n";
  const std::string long_text(200000, 'x');
  {
    File f = File::create(p);
    f.write_string("/text/utf8", utf8);
    f.write_string("/text/empty", "");
    f.write_string("/text/long", long_text);
    f.write_string("/text/utf8", utf8 + "!");  // overwrite in place
    f.commit();
  }
  File r = File::open_read(p);
  EXPECT_EQ(r.read_string("/text/utf8"), utf8 + "!");
  EXPECT_EQ(r.read_string("/text/empty"), "");
  EXPECT_EQ(r.read_string("/text/long"), long_text);
  hid_t d = H5Dopen2(r.id(), "/text/utf8", H5P_DEFAULT);
  hid_t t = H5Dget_type(d), s = H5Dget_space(d);
  EXPECT_EQ(H5Tget_class(t), H5T_STRING);
  EXPECT_GT(H5Tis_variable_str(t), 0);
  EXPECT_EQ(H5Tget_cset(t), H5T_CSET_UTF8);
  EXPECT_EQ(H5Sget_simple_extent_type(s), H5S_SCALAR);
  H5Sclose(s);
  H5Tclose(t);
  H5Dclose(d);
  EXPECT_THROW(r.read_double("/text/utf8"), cf::DataError);
  EXPECT_THROW(r.read_string("/text"), cf::DataError);  // a group, not a dataset
}

TEST(H5File, AttributesRoundTripAndAreReplaced) {
  auto dir = cf::test::scratch_dir("h5_attrs");
  const fs::path p = dir / "a.h5";
  {
    File f = File::create(p);
    f.create_group("/g/h");
    f.write("/g/data", std::vector<double>{1, 2, 3}, {3});
    f.set_attr("/", "pi", 3.141592653589793);
    f.set_attr("/", "count", std::int64_t{-9007199254740993LL});
    f.set_attr("/g/h", "name", std::string("\xE2\x88\x87\xC2\xB2 u = f"));
    f.set_attr("/g/data", "units", std::string("normalised length"));
    f.set_attr("/g/data", "tiny", std::numeric_limits<double>::denorm_min());
    f.set_attr("/g/h", "name", std::int64_t{5});  // replaced with another type
    f.set_attr("/", "pi", 3.0);
    EXPECT_THROW(f.set_attr("/nope", "x", 1.0), cf::DataError);
    f.commit();
  }
  File r = File::open_read(p);
  EXPECT_EQ(r.attr_double("/", "pi"), 3.0);
  EXPECT_EQ(r.attr_int("/", "count"), -9007199254740993LL);
  EXPECT_EQ(r.attr_int("/g/h", "name"), 5);
  EXPECT_EQ(r.attr_string("/g/data", "units"), "normalised length");
  EXPECT_EQ(r.attr_double("/g/data", "tiny"), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(r.attr_int("/", "complete"), 1);
  EXPECT_TRUE(r.has_attr("/g/data", "units"));
  EXPECT_FALSE(r.has_attr("/g/data", "nope"));
  EXPECT_FALSE(r.has_attr("/missing", "units"));
  EXPECT_THROW(r.attr_double("/g/data", "nope"), cf::DataError);
  EXPECT_THROW(r.attr_int("/", "pi"), cf::DataError);  // float is not an integer
  EXPECT_THROW(r.attr_string("/", "pi"), cf::DataError);
  EXPECT_THROW(r.attr_double("/", "count"), cf::DataError);  // int64 does not fit a double exactly
  try {
    r.attr_double("/g/h", "missing_attr");
    FAIL();
  } catch (const cf::DataError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("missing_attr"), std::string::npos) << e.what();
  }
}

TEST(H5File, GroupsExistAndListSorted) {
  auto dir = cf::test::scratch_dir("h5_groups");
  File f = File::create(dir / "g.h5");
  EXPECT_TRUE(f.exists("/"));
  EXPECT_FALSE(f.exists("/x/y/z"));
  f.create_group("/x/y/z");
  f.create_group("/x/y/z");  // idempotent
  f.write("/x/b", std::vector<std::int32_t>{1}, {1});
  f.write("/x/a10", std::vector<std::int32_t>{1}, {1});
  f.write("/x/a2", std::vector<std::int32_t>{1}, {1});
  EXPECT_TRUE(f.exists("/x/y/z"));
  EXPECT_TRUE(f.exists("/x/b"));
  EXPECT_FALSE(f.exists("/x/b/c"));  // below a dataset
  EXPECT_EQ(f.list("/x"), (std::vector<std::string>{"a10", "a2", "b", "y"}));
  EXPECT_EQ(f.list("/"), (std::vector<std::string>{"x"}));
  EXPECT_THROW(f.create_group("/x/b"), std::logic_error);
  EXPECT_THROW(f.list("/x/b"), cf::DataError);
  EXPECT_THROW(f.exists("relative/path"), std::invalid_argument);
  EXPECT_THROW(f.write("/x/c", std::vector<double>{1, 2}, {3}), std::invalid_argument);
}

TEST(H5File, OverwritesSameShapeAndReplacesOtherShapes) {
  auto dir = cf::test::scratch_dir("h5_overwrite");
  const fs::path p = dir / "o.h5";
  {
    File f = File::create(p);
    f.write("/d", std::vector<double>{1, 2, 3, 4}, {2, 2});
    f.write("/d", std::vector<double>{5, 6, 7, 8}, {2, 2});
    f.write("/e", std::vector<double>{1, 2}, {2});
    f.write("/e", std::vector<std::int32_t>{1, 2, 3}, {3});
    f.commit();
  }
  File r = File::open_read(p);
  EXPECT_EQ(r.read_double("/d"), (std::vector<double>{5, 6, 7, 8}));
  std::vector<hsize_t> d;
  EXPECT_EQ(r.read_int32("/e", &d), (std::vector<std::int32_t>{1, 2, 3}));
  EXPECT_EQ(d, std::vector<hsize_t>{3});
}

TEST(H5File, ReadingMissingDatasetNamesFileAndPath) {
  auto dir = cf::test::scratch_dir("h5_missing");
  const fs::path p = dir / "m.h5";
  {
    File f = File::create(p);
    f.write("/present", std::vector<double>{1}, {1});
    f.commit();
  }
  File r = File::open_read(p);
  try {
    r.read_double("/mesh/nodes");
    FAIL() << "expected DataError";
  } catch (const cf::DataError& e) {
    EXPECT_EQ(e.kind(), "h5-missing");
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/mesh/nodes"), std::string::npos) << e.what();
  }
}

TEST(H5File, UncommittedFileIsNeverVisibleAndLeavesNoTemp) {
  auto dir = cf::test::scratch_dir("h5_uncommitted");
  const fs::path p = dir / "result.h5";
  const fs::path tmp = cf::temp_path_for(p);
  {
    File f = File::create(p);
    f.write("/x", std::vector<double>(20000, 1.0), {20000});
    f.flush();
    EXPECT_TRUE(fs::exists(tmp));
    EXPECT_FALSE(fs::exists(p));
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_FALSE(fs::exists(tmp));
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(H5File, CommitRenamesIntoPlaceWithCompleteFlag) {
  auto dir = cf::test::scratch_dir("h5_commit");
  const fs::path p = dir / "result.h5";
  File f = File::create(p);
  f.write("/x", std::vector<double>{1, 2}, {2});
  File moved = std::move(f);  // ownership of the temp moves too
  moved.commit();
  EXPECT_THROW(moved.commit(), std::logic_error);
  EXPECT_TRUE(fs::exists(p));
  EXPECT_FALSE(fs::exists(cf::temp_path_for(p)));
  File r = File::open_read(p);
  EXPECT_EQ(r.attr_int("/", "complete"), 1);
  EXPECT_EQ(r.read_double("/x"), (std::vector<double>{1, 2}));
  EXPECT_EQ(r.path(), p);
}

TEST(H5File, OpenReadRefusesIncompleteFile) {
  auto dir = cf::test::scratch_dir("h5_incomplete");
  const fs::path p = dir / "run.h5";
  const fs::path copy = dir / "interrupted.h5";
  {
    File f = File::create(p);
    f.write("/snapshots/000000/surface_positions", std::vector<double>(30, 0.5), {10, 3});
    f.flush();
    fs::copy_file(cf::temp_path_for(p), copy);  // what a killed run would leave behind
  }
  EXPECT_FALSE(fs::exists(p));
  try {
    File::open_read(copy);
    FAIL() << "expected IoError";
  } catch (const cf::IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("incomplete"), std::string::npos) << m;
    EXPECT_NE(m.find(copy.string()), std::string::npos) << m;
    EXPECT_NE(m.find("--resume"), std::string::npos) << m;
  }
  EXPECT_THROW(File::open_update(copy), cf::IoError);
}

TEST(H5File, OpenReadReportsMissingAndNonHdf5Files) {
  auto dir = cf::test::scratch_dir("h5_open_errors");
  EXPECT_THROW(File::open_read(dir / "absent.h5"), cf::IoError);
  const fs::path junk = dir / "junk.h5";
  cf::write_file_atomically(junk, [](std::ostream& os) { os << "this is not HDF5\n"; });
  try {
    File::open_read(junk);
    FAIL();
  } catch (const cf::DataError& e) {
    EXPECT_EQ(e.kind(), "not-hdf5");
    EXPECT_NE(std::string(e.what()).find(junk.string()), std::string::npos);
  }
  EXPECT_THROW(File::open_read(dir), cf::IoError);
}

TEST(H5File, CreateInMissingFolderFailsBeforeWriting) {
  auto dir = cf::test::scratch_dir("h5_nofolder");
  const fs::path missing = dir / "no_such_folder";
  const fs::path p = missing / "out.h5";
  try {
    File::create(p);
    FAIL() << "expected IoError";
  } catch (const cf::IoError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_TRUE(fs::is_empty(dir));
}

namespace {

// Runs `body` in a forked child whose file-size limit is `limit_bytes` (SIGXFSZ ignored, so
// write() fails with EFBIG instead of killing it). The child exits like the CLI does, through
// std::exit (atexit handlers run: a crash in HDF5's clean-up would show as a signal), with the
// IoError's exit code, and sends its message through a pipe; 0 = no error, 99 = some other
// exception.
struct ChildResult {
  int exit_code = -1;
  pid_t pid = -1;
  std::string message;
};
ChildResult run_with_file_size_limit(rlim_t limit_bytes, const std::function<void()>& body) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  std::fflush(nullptr);  // the child must not repeat the parent's buffered output
  pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit rl{limit_bytes, limit_bytes};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    int code = 0;
    std::string msg;
    try {
      body();
    } catch (const cf::IoError& e) {
      code = e.exit_code();
      msg = e.what();
    } catch (const std::exception& e) {
      code = 99;
      msg = e.what();
    }
    if (!msg.empty() && ::write(fds[1], msg.data(), msg.size()) < 0) code = 98;
    ::close(fds[1]);
    std::exit(code);
  }
  ::close(fds[1]);
  ChildResult r;
  r.pid = pid;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) r.message.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
  return r;
}

fs::path temp_of_pid(const fs::path& p, pid_t pid) {
  fs::path t = p;
  t += ".tmp-" + std::to_string(pid);
  return t;
}

}  // namespace

TEST(H5File, FileSizeLimitDuringChunkedWriteGivesIoErrorAndNoFile) {
  auto dir = cf::test::scratch_dir("h5_fsize_chunked");
  const fs::path p = dir / "big.h5";
  ChildResult r = run_with_file_size_limit(256 * 1024, [&] {
    std::vector<double> v(256 * 1024);  // 2 MiB of incompressible values
    std::mt19937_64 rng(7);
    for (double& x : v) x = std::ldexp(static_cast<double>(rng() >> 11), -53);
    File f = File::create(p);
    f.write("/snapshots/000001/node_positions", v, {v.size() / 4, 4});
    f.commit();
  });
  EXPECT_EQ(r.exit_code, cf::IoError("").exit_code()) << r.message;
  EXPECT_NE(r.message.find(p.string()), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("/snapshots/000001/node_positions"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("File too large"), std::string::npos) << r.message;
  EXPECT_FALSE(fs::exists(p));
  EXPECT_FALSE(fs::exists(temp_of_pid(p, r.pid)));
}

TEST(H5File, FileSizeLimitDuringContiguousWriteGivesIoErrorAndNoFile) {
  auto dir = cf::test::scratch_dir("h5_fsize_contig");
  const fs::path p = dir / "small.h5";
  // 60 kB contiguous dataset against a 16 KiB limit: the raw data goes through HDF5's sieve
  // buffer, so the failure may surface at flush/close inside commit(): still an IoError.
  ChildResult r = run_with_file_size_limit(16 * 1024, [&] {
    File f = File::create(p);
    f.write("/x", std::vector<double>(7500, 0.25), {7500});
    f.commit();
  });
  EXPECT_EQ(r.exit_code, cf::IoError("").exit_code()) << r.message;
  EXPECT_NE(r.message.find(p.string()), std::string::npos) << r.message;
  EXPECT_FALSE(fs::exists(p));
  EXPECT_FALSE(fs::exists(temp_of_pid(p, r.pid)));
  // Control: the same write under a generous limit succeeds (the failure above is the limit's).
  ChildResult ok = run_with_file_size_limit(4 * 1024 * 1024, [&] {
    File f = File::create(p);
    f.write("/x", std::vector<double>(7500, 0.25), {7500});
    f.commit();
  });
  EXPECT_EQ(ok.exit_code, 0) << ok.message;
  EXPECT_TRUE(fs::exists(p));
}

TEST(H5File, OpenUpdateEditsACopyAndRenamesOnCommit) {
  auto dir = cf::test::scratch_dir("h5_update");
  const fs::path p = dir / "r.h5";
  {
    File f = File::create(p);
    f.write("/a", std::vector<double>{1, 2}, {2});
    f.commit();
  }
  {
    File u = File::open_update(p);
    u.write("/analysis/x", std::vector<double>{3}, {1});
    u.write("/a", std::vector<double>{9, 9}, {2});
    // The original is untouched until commit().
    File r = File::open_read(p);
    EXPECT_FALSE(r.exists("/analysis"));
    EXPECT_EQ(r.read_double("/a"), (std::vector<double>{1, 2}));
  }  // destroyed without commit: the original stays as it was, the copy is removed
  {
    File r = File::open_read(p);
    EXPECT_FALSE(r.exists("/analysis"));
  }
  EXPECT_FALSE(fs::exists(cf::temp_path_for(p)));
  {
    File u = File::open_update(p);
    u.write("/analysis/x", std::vector<double>{3}, {1});
    u.commit();
  }
  File r = File::open_read(p);
  EXPECT_EQ(r.read_double("/analysis/x"), std::vector<double>{3});
  EXPECT_EQ(r.read_double("/a"), (std::vector<double>{1, 2}));
  EXPECT_EQ(r.attr_int("/", "complete"), 1);
  EXPECT_FALSE(fs::exists(cf::temp_path_for(p)));
}

TEST(H5File, TruncatedFileIsRefusedQuietlyNamingTheFile) {
  auto dir = cf::test::scratch_dir("h5_truncated");
  const fs::path p = dir / "t.h5";
  {
    File f = File::create(p);
    f.write("/x", std::vector<double>(50000, 0.5), {50000});
    f.commit();
  }
  {
    // Calls that fail inside HDF5 (a link lookup below a dataset) print nothing: HDF5's
    // automatic "HDF5-DIAG: Error detected" dump is off, errors travel as exceptions.
    File r = File::open_read(p);
    testing::internal::CaptureStderr();
    EXPECT_FALSE(r.exists("/x/below_a_dataset"));
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  }
  const auto full = fs::file_size(p);
  fs::resize_file(p, full / 2);  // e.g. a copy cut short
  testing::internal::CaptureStderr();
  try {
    File r = File::open_read(p);
    r.read_double("/x");
    FAIL() << "a truncated file was read";
  } catch (const cf::DataError& e) {
    EXPECT_EQ(e.kind(), "h5-corrupt");
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(H5File, IntAndCStringAttributesPickTheIntegerAndStringOverloads) {
  auto dir = cf::test::scratch_dir("h5_attr_overloads");
  const fs::path p = dir / "o.h5";
  {
    File f = File::create(p);
    f.set_attr("/", "n", 7);
    f.set_attr("/", "s", "text");
    f.commit();
  }
  File r = File::open_read(p);
  EXPECT_EQ(r.attr_int("/", "n"), 7);
  EXPECT_EQ(r.attr_string("/", "s"), "text");
  EXPECT_THROW(r.attr_double("/", "n"), cf::DataError);  // stored as int64, not as a float
}
