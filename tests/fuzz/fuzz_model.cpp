// libFuzzer target: the model loader must reject any byte string with ModelFileError, never crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "model_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    lw::parseModel(std::string(reinterpret_cast<const char*>(data), size), "fuzz", 0);
  } catch (const lw::ModelFileError&) {
  }
  return 0;
}
