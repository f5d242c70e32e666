// check_output_paths refuses outputs that would destroy something before any work starts, and
// remove_stale_temporaries_in removes only the temporaries of dead writers.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "host/core/error.hpp"
#include "host/core/output_path.hpp"
#include "testutil.hpp"

namespace cf {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& p) { std::ofstream(p) << "x"; }

// A pid that existed and has exited (reaped), for "dead writer" temporaries.
pid_t dead_pid() {
  const pid_t p = ::fork();
  if (p == 0) ::_exit(0);
  int st = 0;
  ::waitpid(p, &st, 0);
  return p;
}

TEST(OutputPath, RefusesFoldersFifosAndInputs) {
  const fs::path d = test::scratch_dir("output_path");
  touch(d / "mesh.mesh");
  touch(d / "old.h5");
  fs::create_directories(d / "folder");
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0644), 0);
  const std::vector<CommandPath> in{{d / "mesh.mesh", "mesh", ""}};
  EXPECT_NO_THROW(check_output_paths({{d / "old.h5", "--out", ""}, {d / "new.h5", "--checkpoint", ""}}, in));
  EXPECT_THROW(check_output_paths({{d / "folder", "--out", ""}}, in), UsageError);
  EXPECT_THROW(check_output_paths({{d / "fifo", "--out", ""}}, in), UsageError);
  EXPECT_TRUE(fs::is_fifo(d / "fifo"));
  EXPECT_THROW(check_output_paths({{d / "mesh.mesh", "--out", ""}}, in), UsageError);
  // the input by another spelling, a symbolic link and a hard link
  EXPECT_THROW(check_output_paths({{d / "folder" / ".." / "mesh.mesh", "--out", ""}}, in), UsageError);
  fs::create_symlink(d / "mesh.mesh", d / "soft.mesh");
  fs::create_hard_link(d / "mesh.mesh", d / "hard.mesh");
  EXPECT_THROW(check_output_paths({{d / "soft.mesh", "--out", ""}}, in), UsageError);
  EXPECT_THROW(check_output_paths({{d / "hard.mesh", "--out", ""}}, in), UsageError);
  // one output twice, the second not existing yet, spelled relative and absolute
  const fs::path cwd = fs::current_path();
  fs::current_path(d);
  EXPECT_THROW(check_output_paths({{"r.h5", "--out", ""}, {d / "folder" / ".." / "r.h5", "--checkpoint", ""}}, {}),
               UsageError);
  fs::current_path(cwd);
  // a missing or non-folder parent: IoError naming the path
  try {
    check_output_paths({{d / "no" / "r.h5", "--out", ""}}, in);
    FAIL() << "a missing folder was accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_THROW(check_output_paths({{d / "old.h5" / "r.h5", "--out", ""}}, in), IoError);
  // the message says what to change: the remedy given, else "choose another <role>"
  try {
    check_output_paths({{d / "folder", "result file", "copy it elsewhere"}}, {});
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("copy it elsewhere"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--out"), std::string::npos) << e.what();
  }
}

TEST(OutputPath, DeviceNodeRefused) {
  const fs::path d = test::scratch_dir("output_path_dev");
  // A private character device (1,3 = null) where permitted: never the system's /dev/null.
  if (::mknod((d / "null").c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) GTEST_SKIP() << "mknod not permitted";
  EXPECT_THROW(check_output_paths({{d / "null", "--out", ""}}, {}), UsageError);
  fs::create_symlink(d / "null", d / "link");
  EXPECT_THROW(check_output_paths({{d / "link", "--out", ""}}, {}), UsageError);
  EXPECT_TRUE(fs::is_character_file(d / "null"));
}

TEST(OutputPath, StaleTemporariesOfDeadWritersOnly) {
  const fs::path d = test::scratch_dir("stale_tmp");
  const pid_t dead = dead_pid();
  const std::string live = std::to_string(::getppid());
  touch(d / ("r.h5.ckpt.h5.tmp-" + std::to_string(dead)));
  touch(d / ("r.h5.tmp-" + std::to_string(dead)));
  touch(d / ("other.h5.tmp-" + std::to_string(dead)));
  touch(d / ("r.h5.ckpt.h5.tmp-" + live));
  touch(d / "r.h5.tmp-notapid");
  EXPECT_EQ(remove_stale_temporaries_in(d, "r.h5.ckpt.h5"), 1);
  EXPECT_FALSE(fs::exists(d / ("r.h5.ckpt.h5.tmp-" + std::to_string(dead))));
  EXPECT_TRUE(fs::exists(d / ("r.h5.tmp-" + std::to_string(dead))));  // another stem
  EXPECT_TRUE(fs::exists(d / ("r.h5.ckpt.h5.tmp-" + live)));
  EXPECT_EQ(remove_stale_temporaries_in(d), 2);  // every stem: r.h5 and other.h5 of the dead pid
  EXPECT_TRUE(fs::exists(d / ("r.h5.ckpt.h5.tmp-" + live)));
  EXPECT_TRUE(fs::exists(d / "r.h5.tmp-notapid"));
}

}  // namespace
}  // namespace cf
