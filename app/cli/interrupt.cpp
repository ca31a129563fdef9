#include "interrupt.h"

#include <csignal>
#include <ctime>
#include <unistd.h>

namespace lw::app {
namespace {
std::atomic<bool> g_interrupted{false};
std::atomic<long long> g_first_ns{0};

long long nowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);  // async-signal-safe
  return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void onSigint(int) {
  const long long now = nowNs();
  if (g_interrupted.exchange(true)) {
    // A second Ctrl-C aborts at once; one signal delivered twice (to the process and to its
    // group, as `timeout` does) within half a second counts once.
    if (now - g_first_ns.load() > 500000000LL) _exit(130);
    return;
  }
  g_first_ns = now;
  const char msg[] = "\nlatentwalk: interrupt received, stopping (press Ctrl-C again to abort)\n";
  [[maybe_unused]] auto n = ::write(2, msg, sizeof msg - 1);
}
}  // namespace

void installInterruptHandler() { std::signal(SIGINT, onSigint); }
const std::atomic<bool>& interruptRequested() { return g_interrupted; }
}  // namespace lw::app
