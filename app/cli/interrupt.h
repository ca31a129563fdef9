// Ctrl-C handling: the first SIGINT asks long work to stop cleanly (nothing half-written),
// the second one exits at once.
#pragma once
#include <atomic>

namespace lw::app {
void installInterruptHandler();
const std::atomic<bool>& interruptRequested();
}  // namespace lw::app
