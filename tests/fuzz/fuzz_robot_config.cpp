// libFuzzer target: the robot config parser must reject bad JSON with RobotConfigError, never crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "robot_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    lw::parseRobotConfig(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const lw::RobotConfigError&) {
  }
  return 0;
}
