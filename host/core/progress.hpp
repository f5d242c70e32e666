#pragma once
// Progress reporting for long loops (simulation steps, study members) on stderr.
// On a terminal: one line redrawn in place, at most every 0.2 s
//   "simulate: 1200/22000 steps (5%)  530 steps/s  2.1e+07 tet-steps/s  elapsed 2.3s  ETA 39.2s  t=0.0268".
// Otherwise (a file, a pipe, a Slurm log): one plain line every `log_interval_s` seconds
// (default: log::progress_interval(), `--progress-interval`, 30 s), never \r or escapes.
// `quiet` (or a log level above info, host/core/log.hpp): nothing.
// Rates count from begin() (or the first update()), so a resumed run's earlier steps are not
// work of this session; no line is drawn before some work was done, so the first line carries
// a measured rate and ETA.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

namespace cf {

class Progress {
 public:
  /// `label` prefixes every line ("simulate", "study"); `total` units of work ("steps", "members").
  /// log_interval_s < 0: log::progress_interval().
  Progress(std::string label, long long total, std::string unit, bool quiet = false, double log_interval_s = -1);
  ~Progress();
  /// The clock starts now with `done` units already complete (a resumed run's start step).
  void begin(long long done);
  /// `more` of the units counted as done were done before this process (a resumed study member).
  void add_before(long long more) { before_ += more; }
  /// Each unit is `work` finer units (a step of T tets: T tet-steps); the line adds that rate.
  void set_work_per_unit(double work, std::string work_unit);
  /// Reports that `done` units are complete; `extra` is appended (e.g. "t=0.2012 GI=1.08").
  /// Cheap when called often: draws at most every 0.2 s (TTY) or log_interval_s (log).
  void update(long long done, const std::string& extra = "");
  /// Final line (always printed unless quiet).
  void finish(const std::string& extra = "");
  /// Human-readable duration: "3m55s", "1h02m", "12.3s".
  static std::string format_duration(double seconds);
  /// The line update() would draw now (no drawing).
  std::string line(long long done, const std::string& extra) const;

 private:
  std::string label_, unit_, work_unit_;
  long long total_, start_done_ = -1, last_done_ = 0, before_ = 0;
  double work_per_unit_ = 0;
  bool quiet_, tty_, escapes_, finished_ = false, drawn_ = false;
  std::size_t drawn_width_ = 0;
  double interval_;
  std::chrono::steady_clock::time_point t0_, last_draw_;
};

/// The progress of one running member of a study, as its process writes it next to its result
/// ("<member>.h5.progress", RunSpec::progress_file) every ~2 s and after its first steps, for
/// the study's parent process to sum (host/study/simulate_members.cpp). Text, one "key value"
/// per line: steps_done, steps_total, start_step, tets, elapsed_s.
struct ProgressStatus {
  long long steps_done = 0, steps_total = 0, start_step = 0, tets = 0;
  double elapsed_s = 0;
};
/// Written as "<path>.tmp-<pid>" renamed over `path` (a reader never sees half a file); a
/// failure to write is ignored (the status is advisory; the run goes on).
void write_progress_status(const std::filesystem::path& path, const ProgressStatus& s);
/// std::nullopt when the file is missing or not a complete status.
std::optional<ProgressStatus> read_progress_status(const std::filesystem::path& path);

}  // namespace cf
