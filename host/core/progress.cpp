#include "host/core/progress.hpp"

#include <unistd.h>

#include <cmath>

namespace cf {

Progress::Progress(std::string label, long long total, std::string unit, bool quiet, double log_interval_s)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      quiet_(quiet),
      tty_(::isatty(STDERR_FILENO) == 1),
      interval_(log_interval_s),
      t0_(std::chrono::steady_clock::now()),
      last_draw_(t0_) {}

Progress::~Progress() {
  if (tty_ && !quiet_ && !finished_) std::fputc('\n', stderr);
}

std::string Progress::format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600, (static_cast<int>(s) % 3600) / 60);
  }
  return buf;
}

std::string Progress::line(long long done, const std::string& extra) const {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const long long base = start_done_ < 0 ? 0 : start_done_;
  const double rate = el > 0 ? static_cast<double>(done - base) / el : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : NAN;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %lld/%lld %s (%.0f%%)  %.3g %s/s  elapsed %s  ETA %s", label_.c_str(), done,
                total_, unit_.c_str(),
                total_ > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0, rate,
                unit_.c_str(), format_duration(el).c_str(), format_duration(eta).c_str());
  std::string s = buf;
  if (!extra.empty()) s += "  " + extra;
  return s;
}

void Progress::update(long long done, const std::string& extra) {
  if (start_done_ < 0) {
    start_done_ = done;  // a resumed run starts part-way: rates count from here
    t0_ = std::chrono::steady_clock::now();
  }
  last_done_ = done;
  if (quiet_) return;
  auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if (since < (tty_ ? 0.2 : interval_)) return;
  last_draw_ = now;
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s", line(done, extra).c_str());
  } else {
    std::fprintf(stderr, "%s\n", line(done, extra).c_str());
  }
  std::fflush(stderr);
}

void Progress::finish(const std::string& extra) {
  if (finished_) return;
  finished_ = true;
  if (quiet_) return;
  std::fprintf(stderr, "%s%s\n", tty_ ? "\r\033[K" : "", line(last_done_, extra).c_str());
  std::fflush(stderr);
}

}  // namespace cf
