#include "host/core/signals.hpp"

#include <atomic>
#include <csignal>

namespace cf {
namespace {
std::atomic<int> g_signal{0};

extern "C" void cf_on_stop_signal(int sig) {
  if (g_signal.load() != 0) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_signal.store(sig);
}
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = cf_on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int stop_requested() { return g_signal.load(); }

}  // namespace cf
