#include "host/core/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "host/core/log.hpp"

namespace cf {

Progress::Progress(std::string label, long long total, std::string unit, bool quiet, double log_interval_s)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      quiet_(quiet || !log::show_info()),
      tty_(log::stderr_is_tty()),
      escapes_(log::stderr_is_color_terminal()),
      interval_(log_interval_s < 0 ? log::progress_interval() : log_interval_s),
      t0_(std::chrono::steady_clock::now()),
      last_draw_(t0_) {}

Progress::~Progress() {
  if (tty_ && !quiet_ && !finished_ && drawn_) std::fputc('\n', stderr);
}

void Progress::begin(long long done) {
  start_done_ = done;
  last_done_ = done;
  t0_ = std::chrono::steady_clock::now();
  last_draw_ = t0_;
}

void Progress::set_work_per_unit(double work, std::string work_unit) {
  work_per_unit_ = work;
  work_unit_ = std::move(work_unit);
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
  const long long base = (start_done_ < 0 ? 0 : start_done_) + before_;
  const double rate = el > 0 ? static_cast<double>(done - base) / el : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : NAN;
  char buf[320];
  int n = std::snprintf(
      buf, sizeof buf, "%s: %lld/%lld %s (%.0f%%)  %.3g %s/s", label_.c_str(), done, total_, unit_.c_str(),
      total_ > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0, rate, unit_.c_str());
  if (work_per_unit_ > 0 && n > 0 && n < static_cast<int>(sizeof buf))
    n += std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), "  %.3g %s/s", rate * work_per_unit_,
                       work_unit_.c_str());
  if (n > 0 && n < static_cast<int>(sizeof buf))
    std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), "  elapsed %s  ETA %s", format_duration(el).c_str(),
                  format_duration(eta).c_str());
  std::string s = buf;
  if (!extra.empty()) s += "  " + extra;
  return s;
}

void Progress::update(long long done, const std::string& extra) {
  if (start_done_ < 0) begin(0);
  last_done_ = done;
  if (quiet_) return;
  // Nothing to measure yet: the first line waits for the first completed work.
  if (done <= start_done_ + before_) return;
  auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  // The first line comes at once on a terminal; in a log, after the first interval.
  if (since < (tty_ ? (drawn_ ? 0.2 : 0.0) : interval_)) return;
  last_draw_ = now;
  drawn_ = true;
  if (tty_) {
    const std::string l = line(done, extra);
    // \r and the rest of the old line erased: by "ESC [ K" on a colour terminal, by spaces
    // where escapes are not wanted (NO_COLOR).
    const std::string pad = drawn_width_ > l.size() ? std::string(drawn_width_ - l.size(), ' ') : "";
    std::fprintf(stderr, "\r%s%s", escapes_ ? "\033[K" : "", (l + (escapes_ ? "" : pad)).c_str());
    drawn_width_ = l.size();
  } else {
    std::fprintf(stderr, "%s\n", line(done, extra).c_str());
  }
  std::fflush(stderr);
}

void Progress::finish(const std::string& extra) {
  if (finished_) return;
  finished_ = true;
  if (quiet_) return;
  std::string l = line(last_done_, extra);
  if (tty_ && drawn_ && !escapes_ && drawn_width_ > l.size()) l += std::string(drawn_width_ - l.size(), ' ');
  std::fprintf(stderr, "%s%s\n", tty_ && drawn_ ? (escapes_ ? "\r\033[K" : "\r") : "", l.c_str());
  std::fflush(stderr);
}

void write_progress_status(const std::filesystem::path& path, const ProgressStatus& s) {
  const std::filesystem::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) return;
    f << "steps_done " << s.steps_done << "\nsteps_total " << s.steps_total << "\nstart_step " << s.start_step
      << "\ntets " << s.tets << "\nelapsed_s " << s.elapsed_s << "\n";
    if (!f.flush()) {
      f.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      return;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) std::filesystem::remove(tmp, ec);
}

std::optional<ProgressStatus> read_progress_status(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) return std::nullopt;
  std::map<std::string, double> kv;
  std::string key;
  double v = 0;
  while (f >> key >> v) kv[key] = v;
  for (const char* k : {"steps_done", "steps_total", "start_step", "tets", "elapsed_s"})
    if (!kv.count(k)) return std::nullopt;
  ProgressStatus s;
  s.steps_done = static_cast<long long>(kv["steps_done"]);
  s.steps_total = static_cast<long long>(kv["steps_total"]);
  s.start_step = static_cast<long long>(kv["start_step"]);
  s.tets = static_cast<long long>(kv["tets"]);
  s.elapsed_s = kv["elapsed_s"];
  return s;
}

}  // namespace cf
