// libFuzzer target: the trajectory CSV reader must reject bad text with TrajectoryError, never crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "trajectory_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    lw::parseTrajectoryCsv(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const lw::TrajectoryError&) {
  }
  return 0;
}
