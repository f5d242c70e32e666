// Atomic output files and strict TOML reading.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/toml_reader.hpp"
#include "testutil.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream is(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(is), {});
}

TEST(AtomicFile, CommitMovesIntoPlaceAndAbortLeavesNothing) {
  fs::path dir = test::scratch_dir("atomic");
  fs::path p = dir / "out.txt";
  write_file_atomically(p, [](std::ostream& os) { os << "hello"; });
  EXPECT_EQ(slurp(p), "hello");
  EXPECT_FALSE(fs::exists(temp_path_for(p)));
  // An exception inside the writer leaves the old file untouched and no temporary behind.
  EXPECT_THROW(write_file_atomically(p,
                                     [](std::ostream& os) {
                                       os << "partial";
                                       throw IoError("simulated failure");
                                     }),
               IoError);
  EXPECT_EQ(slurp(p), "hello");
  EXPECT_FALSE(fs::exists(temp_path_for(p)));
}

TEST(AtomicFile, MissingFolderIsAnIoErrorNamingThePath) {
  fs::path p = test::scratch_dir("atomic2") / "no" / "such" / "dir" / "x.txt";
  try {
    write_file_atomically(p, [](std::ostream& os) { os << "x"; });
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos);
    EXPECT_EQ(e.exit_code(), 1);
  }
}

TEST(StrictToml, ReadsValuesAndRejectsUnknownKeysWithLine) {
  auto t = parse_toml_string("title = 'x'\n[model]\nmu = 1.5\nK = 5\nsteps = [1, 2]\ntypo_key = 3\n", "run.toml");
  StrictTable root(t, "run.toml");
  std::string title;
  root.get("title", title);
  EXPECT_EQ(title, "x");
  StrictTable m = root.sub("model");
  double mu = 0, K = 0;
  std::vector<long long> steps;
  m.get("mu", mu, [](double v) { return v > 0 ? "" : "must be > 0"; });
  m.get("K", K);  // integer accepted as double
  m.get("steps", steps);
  EXPECT_EQ(mu, 1.5);
  EXPECT_EQ(K, 5.0);
  EXPECT_EQ(steps, (std::vector<long long>{1, 2}));
  try {
    m.finish();
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("run.toml:6: model.typo_key: unknown key"), std::string::npos) << e.what();
    EXPECT_EQ(e.exit_code(), 2);
  }
  root.finish();  // title and model were read
}

TEST(StrictToml, RangeTypeAndSyntaxErrorsNameTheKey) {
  auto t = parse_toml_string("mu = -1.0\nname = 3\nmode = 'fast'\n", "c.toml");
  StrictTable root(t, "c.toml");
  double mu = 1;
  EXPECT_THROW(root.get("mu", mu, [](double v) { return v > 0 ? "" : "must be > 0"; }), UsageError);
  std::string name;
  EXPECT_THROW(root.get("name", name), UsageError);
  std::string mode;
  try {
    root.get("mode", mode, {"block", "atomic"});
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("c.toml:3: mode: 'fast' is not one of: block, atomic"), std::string::npos)
        << e.what();
  }
  try {
    parse_toml_string("a = [1,\n", "bad.toml");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cf
