// libFuzzer target: the headless studio's replay-script parser must reject bad text with
// ReplayScriptError, never crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "studio_script.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    lw::parseReplayScript(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const lw::ReplayScriptError&) {
  }
  return 0;
}
