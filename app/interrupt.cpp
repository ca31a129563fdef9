#include "interrupt.h"

#include <csignal>
#include <unistd.h>

namespace lw::app {
namespace {
std::atomic<bool> g_interrupted{false};
void onSigint(int) {
  if (g_interrupted.exchange(true)) _exit(130);
  const char msg[] = "\nlatentwalk: interrupt received, stopping (press Ctrl-C again to abort)\n";
  [[maybe_unused]] auto n = ::write(2, msg, sizeof msg - 1);
}
}  // namespace

void installInterruptHandler() { std::signal(SIGINT, onSigint); }
const std::atomic<bool>& interruptRequested() { return g_interrupted; }
}  // namespace lw::app
