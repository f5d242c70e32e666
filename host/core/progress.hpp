#pragma once
// Progress reporting for long loops (simulation steps, study members).
// On a terminal: one line redrawn in place ("step 1200/22000  t=0.0268  5300 steps/s  ETA 3m55s").
// Otherwise (CI, Slurm logs): a plain line every `log_interval_s` seconds. `quiet`: nothing.
#include <chrono>
#include <cstdio>
#include <string>

namespace cf {

class Progress {
 public:
  /// `label` prefixes every line ("simulate", "study"); `total` units of work ("steps", "members").
  Progress(std::string label, long long total, std::string unit, bool quiet = false, double log_interval_s = 10.0);
  ~Progress();
  /// Reports that `done` units are complete; `extra` is appended (e.g. "t=0.2012 GI=1.08").
  /// Cheap when called often: draws at most every 0.2 s (TTY) or log_interval_s (log).
  void update(long long done, const std::string& extra = "");
  /// Final line (always printed unless quiet).
  void finish(const std::string& extra = "");
  /// Human-readable duration: "3m55s", "1h02m", "12.3s".
  static std::string format_duration(double seconds);

 private:
  std::string line(long long done, const std::string& extra) const;
  std::string label_, unit_;
  long long total_, start_done_ = -1, last_done_ = 0;
  bool quiet_, tty_, finished_ = false;
  double interval_;
  std::chrono::steady_clock::time_point t0_, last_draw_;
};

}  // namespace cf
