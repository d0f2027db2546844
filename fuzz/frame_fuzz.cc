// Fuzz target: the frame decoders on the datagram's bytes as they are.
#include <cstddef>
#include <cstdint>

#include "frame_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hoptune::fuzz::checkFrames(data, size);
  return 0;
}
