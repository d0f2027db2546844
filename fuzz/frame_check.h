#pragma once
/// @file
/// What both frame targets check: robot::decodeSensorFrame() and
/// decodeCommandFrame() return a DecodeError for any bytes (they throw
/// nothing), and a frame they accept encodes back to exactly the bytes it
/// was decoded from.

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_util.h"
#include "robot/frame_protocol.h"

namespace hoptune::fuzz {

inline void checkFrames(const std::uint8_t* data, std::size_t size) {
  robot::SensorFrame sensor;
  if (robot::decodeSensorFrame(data, size, sensor) == robot::DecodeError::kNone) {
    robot::SensorFrameBytes bytes{};
    robot::encodeSensorFrame(sensor, bytes);
    if (size != bytes.size() || std::memcmp(bytes.data(), data, size) != 0)
      finding("a decoded sensor frame encodes to different bytes");
  }
  robot::CommandFrame command;
  if (robot::decodeCommandFrame(data, size, command) == robot::DecodeError::kNone) {
    robot::CommandFrameBytes bytes{};
    robot::encodeCommandFrame(command, bytes);
    if (size != bytes.size() || std::memcmp(bytes.data(), data, size) != 0)
      finding("a decoded command frame encodes to different bytes");
  }
}

}  // namespace hoptune::fuzz
