// Fuzz target: the frame decoders past the CRC. An input of a frame's size
// gets the CRC-32 of its bytes written into its last four bytes
// (little-endian, docs/robot_protocol.md) before it is decoded, so the
// fuzzer explores the checks behind the CRC; other sizes are decoded as
// they are.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/checksum.h"
#include "frame_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hoptune;
  std::vector<std::uint8_t> frame(data, data + size);
  if (size == robot::kSensorFrameSize || size == robot::kCommandFrameSize) {
    const std::uint32_t crc = common::crc32(frame.data(), size - 4);
    for (int i = 0; i < 4; ++i) frame[size - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  }
  fuzz::checkFrames(frame.data(), frame.size());
  return 0;
}
