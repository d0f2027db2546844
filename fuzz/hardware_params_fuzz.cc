// Fuzz target: the hardware parameter file, robot::hardwareParamsFromText(),
// on the bytes as they are (so the checksum line guards almost every input;
// hardware_sealed_fuzz.cc gets past it).
#include <cstddef>
#include <cstdint>

#include "hardware_params_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hoptune::fuzz::checkHardwareText(hoptune::fuzz::asText(data, size));
  return 0;
}
