// The bad-input corpus (tests/data/bad/, listed in MANIFEST.tsv): every file is refused with
// a DataError of the listed kind whose message starts with the file's path (and "path:N: "
// where the format has lines), contains the listed fragment, and nothing crashes. Every file
// in the folder must be listed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "host/core/error.hpp"
#include "host/io/freesurfer.hpp"
#include "host/io/mesh_io.hpp"
#include "host/io/surface_io.hpp"
#include "io_test_paths.hpp"

namespace cf {
namespace {

struct Entry {
  std::string file, api, kind, fragment, line;
};

std::vector<Entry> read_manifest() {
  const auto path = test::io_test_data_dir() / "bad" / "MANIFEST.tsv";
  std::ifstream is(path);
  EXPECT_TRUE(is.good()) << path;
  std::vector<Entry> out;
  std::string l;
  while (std::getline(is, l)) {
    if (l.empty() || l[0] == '#') continue;
    std::vector<std::string> col;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, '\t')) col.push_back(c);
    if (col.size() == 4) col.emplace_back("-");  // an empty fragment column may be dropped by editors
    EXPECT_EQ(col.size(), 5u) << "malformed manifest line: " << l;
    if (col.size() != 5) continue;
    out.push_back({col[0], col[1], col[2], col[3], col[4]});
  }
  return out;
}

TEST(BadCorpus, EveryFileIsListedAndTheCorpusIsLarge) {
  const auto entries = read_manifest();
  std::set<std::string> listed;
  for (const auto& e : entries) EXPECT_TRUE(listed.insert(e.file).second) << "listed twice: " << e.file;
  std::set<std::string> present;
  for (const auto& de : std::filesystem::directory_iterator(test::io_test_data_dir() / "bad")) {
    const std::string n = de.path().filename().string();
    if (n == "MANIFEST.tsv" || de.is_directory()) continue;  // config/ has its own manifest (cli.bad_configs)
    present.insert(n);
    EXPECT_TRUE(listed.count(n)) << n << " is in tests/data/bad but not in MANIFEST.tsv";
  }
  for (const auto& n : listed) EXPECT_TRUE(present.count(n)) << n << " is listed but absent";
  EXPECT_GE(entries.size(), 40u);
  // Every format is covered.
  for (const char* ext : {".mesh", ".msh", ".vtu", ".off", ".stl", ".ply", ".gii", ".pial", ".curv"}) {
    EXPECT_TRUE(std::any_of(listed.begin(), listed.end(), [&](const std::string& n) { return n.ends_with(ext); }))
        << ext;
  }
}

TEST(BadCorpus, EveryFileIsRefusedWithItsKindFileLineAndFragment) {
  for (const Entry& e : read_manifest()) {
    SCOPED_TRACE(e.file);
    const std::string path = (test::io_test_data_dir() / "bad" / e.file).string();
    try {
      if (e.api == "tet") {
        (void)load_tet_mesh(path);
      } else if (e.api == "surface") {
        (void)read_surface(path);
      } else if (e.api == "morph") {
        (void)read_freesurfer_morph(path);
      } else {
        ADD_FAILURE() << "unknown api '" << e.api << "'";
        continue;
      }
      ADD_FAILURE() << "accepted, expected a DataError of kind " << e.kind;
    } catch (const DataError& err) {
      const std::string msg = err.what();
      EXPECT_EQ(err.kind(), e.kind) << msg;
      EXPECT_EQ(err.exit_code(), 1);
      const std::string prefix = e.line == "-" ? path + ": " : path + ":" + e.line + ": ";
      EXPECT_EQ(msg.rfind(prefix, 0), 0u) << "expected the message to start with '" << prefix << "': " << msg;
      EXPECT_NE(msg.find(e.fragment), std::string::npos) << "fragment '" << e.fragment << "' missing: " << msg;
    } catch (const std::exception& other) {
      ADD_FAILURE() << "threw a non-DataError: " << other.what();
    }
  }
}

}  // namespace
}  // namespace cf
