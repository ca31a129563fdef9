// libFuzzer target: the dataset loader must reject any byte string with DatasetError, never crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    lw::parseDataset(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const lw::DatasetError&) {
  }
  return 0;
}
