// Member files of a study (host/study/member_files.hpp), the comparison status of a result
// (host/study/study_analysis.hpp) and where the figure script is found (host/study/figures.hpp).
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "host/core/error.hpp"
#include "host/output/h5file.hpp"
#include "host/study/figures.hpp"
#include "host/study/member_files.hpp"
#include "host/study/study_analysis.hpp"
#include "testutil.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;

void touch(const fs::path& p) { std::ofstream(p) << "x"; }

TEST(MemberFiles, PathsFollowTheMemberName) {
  Member m;
  m.a = 0.9;
  m.b = 1.1;
  EXPECT_EQ(member_result_path("out", m), fs::path("out/members/a0.9000_b1.1000.h5"));
  EXPECT_EQ(member_analysis_path("out", m), fs::path("out/members/a0.9000_b1.1000.analysis.h5"));
}

TEST(MemberFiles, StaleTemporariesOfDeadWritersAreRemovedOnly) {
  const auto dir = cf::test::scratch_dir("member_files_stale");
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);  // reaped: the pid names no process now
  const auto dead = dir / ("m.h5.tmp-" + std::to_string(child));
  const auto alive = dir / ("m.h5.tmp-" + std::to_string(::getpid()));
  const auto not_pid = dir / "m.h5.tmp-abc";
  const auto huge = dir / "m.h5.tmp-99999999999999999999999";
  const auto result = dir / "m.h5";
  for (const auto& p : {dead, alive, not_pid, huge, result}) touch(p);
  remove_stale_temporaries(dir);
  EXPECT_FALSE(fs::exists(dead));
  for (const auto& p : {alive, not_pid, huge, result}) EXPECT_TRUE(fs::exists(p)) << p;
}

TEST(MemberFiles, LockExcludesAnotherProcessUntilReleased) {
  const auto dir = cf::test::scratch_dir("member_files_lock");
  const fs::path lock = dir / "m.h5.lock";
  auto try_in_child = [&] {  // 0: the child got the lock, 1: it was held
    const pid_t c = ::fork();
    if (c == 0) {
      const int fd = ::open(lock.c_str(), O_RDWR);
      ::_exit(fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0 ? 0 : 1);
    }
    int st = 0;
    ::waitpid(c, &st, 0);
    return WEXITSTATUS(st);
  };
  {
    const MemberLock held(lock, "member 0", true);
    EXPECT_EQ(try_in_child(), 1);
  }
  EXPECT_EQ(try_in_child(), 0);
}

TEST(StudyAnalysis, ComparisonStatusFromTheStructuredResult) {
  analysis::CompareResult r;
  r.a.status = r.b.status = "OK";
  r.r_ab.ok = r.r_ba.ok = true;
  EXPECT_EQ(comparison_status(r), h5::ComparisonStatus::Ok);
  r.b.status = "GATE";
  EXPECT_EQ(comparison_status(r), h5::ComparisonStatus::Gate);
  r.a.status = "NODAL";  // A's problem is reported first
  EXPECT_EQ(comparison_status(r), h5::ComparisonStatus::Nodal);
  r.a.status = "EIGEN";
  EXPECT_EQ(comparison_status(r), h5::ComparisonStatus::Eigen);
  r.a.status = r.b.status = "OK";
  r.r_ab.ok = false;
  r.r_ab.status = "CONSTANT";
  EXPECT_EQ(comparison_status(r), h5::ComparisonStatus::Constant);
  r.r_ab.status = "NONFINITE";
  EXPECT_EQ(comparison_status(r), h5::ComparisonStatus::Other);
}

class PlotScript : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("CORTEXFOLD_PLOT_SCRIPT");
    ::unsetenv("CORTEXFOLD_DATA_DIR");
  }
  void TearDown() override { SetUp(); }
};

// host/study/figures.hpp: the installed location, then $CORTEXFOLD_DATA_DIR, then the source tree (this test
// binary lies inside the build folder, so the source tree is a candidate).
TEST_F(PlotScript, SearchOrderExplicitThenInstallThenDataDirThenSource) {
  ::setenv("CORTEXFOLD_PLOT_SCRIPT", "/p/plot.py", 1);
  ::setenv("CORTEXFOLD_DATA_DIR", "/d", 1);
  const auto c = plot_script_candidates();
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0], fs::path("/p/plot.py"));
  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  EXPECT_EQ(c[1], (bin / "../share/cortexfold/plot_study.py").lexically_normal());
  EXPECT_EQ(c[2], fs::path("/d/plot_study.py"));
  EXPECT_EQ(c[3], fs::path(kSourceDir) / "scripts" / "plot_study.py");
}

TEST_F(PlotScript, FoundInTheDataDirBeforeTheSourceTree) {
  const auto dir = cf::test::scratch_dir("plot_script_data_dir");
  touch(dir / "plot_study.py");
  ::setenv("CORTEXFOLD_DATA_DIR", dir.c_str(), 1);
  EXPECT_EQ(find_plot_script(), dir / "plot_study.py");
  ::unsetenv("CORTEXFOLD_DATA_DIR");
  EXPECT_EQ(find_plot_script(), fs::path(kSourceDir) / "scripts" / "plot_study.py");
}

TEST_F(PlotScript, AMissingExplicitScriptIsAnErrorNamingIt) {
  ::setenv("CORTEXFOLD_PLOT_SCRIPT", "/nonexistent/plot.py", 1);
  try {
    find_plot_script();
    ADD_FAILURE() << "accepted a missing $CORTEXFOLD_PLOT_SCRIPT";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/plot.py"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cf
