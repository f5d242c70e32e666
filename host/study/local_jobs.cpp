#include "host/study/local_jobs.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>

#include "host/core/error.hpp"
#include "host/core/signals.hpp"

namespace cf {
namespace {

// fork + exec of one member. Everything the child needs is prepared before fork (only
// async-signal-safe calls between fork and exec).
pid_t start_member(const MemberProcessSpec& spec, int member) {
  std::vector<std::string> args;
  args.push_back(spec.binary);
  args.insert(args.end(), spec.base_args.begin(), spec.base_args.end());
  args.push_back("--member");
  args.push_back(std::to_string(member));
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string threads = std::to_string(spec.threads_per_job);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw IoError(fmt::format("cannot start a process for member {} ({})", member, std::strerror(errno)));
  if (pid == 0) {
    // Own process group: a terminal's Ctrl-C reaches only the parent, which forwards it once
    // (a second SIGINT would make the child skip its final checkpoint, host/core/signals.hpp).
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(143);  // the parent died before prctl took effect
    ::setenv("OMP_NUM_THREADS", threads.c_str(), 1);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return fmt::format("exit code {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return fmt::format("killed by signal {} ({})", WTERMSIG(status), ::strsignal(WTERMSIG(status)));
  return "unknown status";
}

}  // namespace

void run_member_processes(const MemberProcessSpec& spec, const std::function<void(int)>& on_done,
                          const std::function<void(const std::vector<int>&)>& on_tick) {
  if (spec.jobs < 1) throw UsageError("--jobs must be >= 1");
  install_stop_handlers();
  // Inherited by every child (set here, not between fork and exec: setenv is not
  // async-signal-safe).
  ::setenv("CORTEXFOLD_LOG_LEVEL", spec.child_log_level.c_str(), 1);
  std::map<pid_t, size_t> running;  // pid -> position in spec.members
  size_t next = 0;
  int forwarded = 0;
  std::string first_failure;
  bool interrupted = false;
  while (next < spec.members.size() || !running.empty()) {
    const int sig = stop_requested();
    if (sig && !forwarded) {
      for (const auto& [pid, k] : running) ::kill(pid, sig);  // each child checkpoints and exits
      forwarded = sig;
    }
    // Start children while there is room, no failure and no stop request.
    while (!sig && first_failure.empty() && next < spec.members.size() &&
           static_cast<int>(running.size()) < spec.jobs) {
      const pid_t pid = start_member(spec, spec.members[next]);
      running[pid] = next++;
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, on_tick ? WNOHANG : 0);
    if (pid == 0) {  // WNOHANG: every child still runs
      std::vector<int> now;
      for (const auto& [p, k] : running) now.push_back(spec.members[k]);
      on_tick(now);
      const timespec pause{0, 200'000'000};
      ::nanosleep(&pause, nullptr);  // a stop signal cuts it short
      continue;
    }
    if (pid < 0) {
      if (errno == EINTR) continue;  // a stop signal: forwarded at the top of the loop
      throw IoError(fmt::format("waiting for the member processes failed ({})", std::strerror(errno)));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const size_t k = it->second;
    running.erase(it);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    // Stopped by the forwarded signal: exit 130/143 after its checkpoint, or killed by the
    // signal itself when it arrived before the child's run had installed its handlers (it
    // was still loading the mesh: nothing to save).
    const bool stopped = (WIFEXITED(status) && (WEXITSTATUS(status) == 130 || WEXITSTATUS(status) == 143)) ||
                         (WIFSIGNALED(status) && (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM));
    if (ok) {
      on_done(spec.members[k]);
    } else if (stopped && (forwarded || stop_requested())) {
      interrupted = true;
    } else if (first_failure.empty()) {
      first_failure = fmt::format(
          "member {} ({}) failed ({}); its messages are above. Fix the cause and rerun: "
          "completed members are kept and interrupted ones resume from their checkpoints",
          spec.members[k], spec.names[k], describe_status(status));
      if (!spec.quiet) spdlog::error("study: {}; waiting for the members still running", first_failure);
    }
  }
  if (!first_failure.empty()) throw DataError("member-failed", first_failure);
  if (interrupted || forwarded) {
    const int sig = forwarded ? forwarded : stop_requested();
    throw Interrupted(fmt::format("study stopped by signal {}; the running members wrote checkpoints: rerun the same "
                                  "command to resume",
                                  sig),
                      sig);
  }
}

}  // namespace cf
