#include "process_setup.h"

#include <malloc.h>
#include <mujoco/mujoco.h>

#include <atomic>
#include <cstdio>

namespace lw::app {
namespace {
void firstFiveToStderr(const char* message) {
  static std::atomic<int> warnings{0};
  if (warnings++ < 5) std::fprintf(stderr, "MuJoCo warning: %s\n", message);
}
}  // namespace

void keepFreedMemoryForReuse() {
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
}

void sendMujocoWarningsToStderr() { mju_user_warning = firstFiveToStderr; }

}  // namespace lw::app
