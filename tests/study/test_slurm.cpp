// Slurm scripts fitted to the cluster: [slurm] keys, the defaults from the run's estimate, and
// the #SBATCH lines they become (host/study/slurm.hpp). The real cluster: tests/slurm.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "host/core/error.hpp"
#include "host/study/slurm.hpp"
#include "host/study/study_config.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(Slurm, TimeFromTetStepsIsDoubledPlusTenMinutesRoundedUpToQuarterHours) {
  // 0 tet-steps: 10 min -> 15 min.
  EXPECT_EQ(slurm_time_for(0, 2e7, 2), "00:15:00");
  // 2e7 tet-steps/CPU-s x 2 CPUs x 3600 s = 1.44e11 tet-steps: 1 h, doubled 2 h + 10 min -> 2:15.
  EXPECT_EQ(slurm_time_for(1.44e11, 2e7, 2), "02:15:00");
  // 30 h of run on 1 CPU: 60 h + 10 min -> 2 days 12:15.
  EXPECT_EQ(slurm_time_for(2e7 * 30 * 3600, 2e7, 1), "2-12:15:00");
}

TEST(Slurm, MemoryIsTheEstimateTimesOneQuarterMorePlus512MiB) {
  EXPECT_EQ(slurm_memory_for(0), "512M");
  EXPECT_EQ(slurm_memory_for(1024.0 * 1024 * 1024), "1792M");  // 1.25 GiB + 512 MiB
  EXPECT_EQ(slurm_memory_for(1), "513M");                      // rounded up
}

TEST(Slurm, ValuesAreCheckedNamingWhere) {
  for (const char* t : {"30", "02:30:00", "1-12", "1-12:00:00", "90:00"}) EXPECT_NO_THROW(check_slurm_time(t, "x"));
  for (const char* t : {"", "2h", "1:2:3:4", "-1"}) EXPECT_THROW(check_slurm_time(t, "x"), UsageError);
  for (const char* m : {"4G", "1500M", "1024"}) EXPECT_NO_THROW(check_slurm_memory(m, "x"));
  for (const char* m : {"4GB", "0", "", "1.5G"}) EXPECT_THROW(check_slurm_memory(m, "x"), UsageError);
  EXPECT_NO_THROW(check_slurm_extra("--constraint=avx2", "x"));
  for (const char* e : {"constraint=avx2", "--", "--a\n#SBATCH --b"})
    EXPECT_THROW(check_slurm_extra(e, "x"), UsageError);
  try {
    check_slurm_time("soon", "study.toml:3: slurm.time");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("study.toml:3: slurm.time: 'soon'"), std::string::npos) << e.what();
  }
}

TEST(Slurm, ConfigSectionIsReadAndBadKeysRejected) {
  const std::string base =
      "[mesh]\npath = \"m.mesh\"\n[grid]\na_values = [1.0]\nb_values = [1.0]\n[snapshots]\nsteps = [10]\n";
  StudyConfig c = parse_study_config(base +
                                         "[slurm]\npartition = \"gpu\"\naccount = \"lab\"\nqos = \"short\"\n"
                                         "time = \"01:00:00\"\nmem = \"8G\"\ncpus_per_task = 8\n"
                                         "extra = [\"--constraint=avx2\"]\ntet_steps_per_cpu_second = 1e7\n",
                                     "s.toml", ".");
  EXPECT_EQ(c.slurm.partition, "gpu");
  EXPECT_EQ(c.slurm.account, "lab");
  EXPECT_EQ(c.slurm.qos, "short");
  EXPECT_EQ(c.slurm.time, "01:00:00");
  EXPECT_EQ(c.slurm.mem, "8G");
  EXPECT_EQ(c.slurm.cpus_per_task, 8);
  EXPECT_EQ(c.slurm.extra, std::vector<std::string>{"--constraint=avx2"});
  EXPECT_DOUBLE_EQ(c.slurm.tet_steps_per_cpu_second, 1e7);
  const StudyConfig d = parse_study_config(base, "s.toml", ".");
  EXPECT_TRUE(d.slurm.time.empty());  // from the estimate
  EXPECT_EQ(d.slurm.cpus_per_task, 2);
  EXPECT_THROW(parse_study_config(base + "[slurm]\ntime = \"2h\"\n", "s.toml", "."), UsageError);
  EXPECT_THROW(parse_study_config(base + "[slurm]\nmemory = \"8G\"\n", "s.toml", "."), UsageError);
  EXPECT_THROW(parse_study_config(base + "[slurm]\ncpus_per_task = 0\n", "s.toml", "."), UsageError);
}

TEST(Slurm, ScriptsCarryEveryOption) {
  const fs::path dir = fs::temp_directory_path() / ("cf-slurm-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  SlurmOptions o;
  o.binary = "/opt/cf/bin/cortexfold";
  o.out_dir = dir;
  o.members = 4;
  o.cpus_per_task = 8;
  o.partition = "gpu";
  o.account = "lab";
  o.qos = "short";
  o.time_limit = "02:15:00";
  o.mem_per_task = "1792M";
  o.extra = {"--constraint=avx2", "--comment=x"};
  const SlurmScripts s = write_slurm_scripts(o);
  for (const fs::path& p : {s.array_script, s.merge_script}) {
    const std::string t = read_all(p);
    for (const char* line : {"#SBATCH --cpus-per-task=8\n", "#SBATCH --partition=gpu\n", "#SBATCH --account=lab\n",
                             "#SBATCH --qos=short\n", "#SBATCH --time=02:15:00\n", "#SBATCH --mem=1792M\n",
                             "#SBATCH --constraint=avx2\n", "#SBATCH --comment=x\n"})
      EXPECT_NE(t.find(line), std::string::npos) << p << " lacks " << line;
  }
  EXPECT_NE(read_all(s.array_script).find("#SBATCH --array=0-3\n"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cf
